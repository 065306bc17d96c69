use hemopt_core::hem::*;
fn main() {
    let args: Vec<f64> = std::env::args().skip(1).map(|a| a.parse().unwrap()).collect();
    let (r0, x0, q0, p0, x1, bell) = (args[0], args[1], args[2], args[3], args[4], args[5] > 0.5);
    let raw = HemRaw { k_r: 512.95e3, c_r: 198.0, a_m: 3e-3, a_p: 3e-3, a_b: 1.59e-3, a_d: 1e-3,
        c_1: 2.06e-11, c_2: 2e-9, c_b: 5e-12, i_i: 6.98e6, r_i: 2.96e8, r_i_turb: 0.0,
        i_d: 5e4, r_d: 2e7, r_d_turb: 5e9, i_b: 2.3e4, r_b: 1e6, r_b_turb: 4e10, x_dmax: 5e-4,
        r_0: r0, x_0: x0, q_0: q0, p_0: p0, x_1: x1, bell, decoupler: Decoupler::Nonlinear };
    let hem = HemParams::new(raw).unwrap();
    let s = hemopt::dynstiff::DynStiffSettings::default();
    for amp in [0.05e-3, 0.1e-3, 0.3e-3, 1e-3] {
        println!("amp {} mm", amp*1e3);
        let fs = [1.0, 3.0, 5.0, 7.0, 9.0, 11.0, 13.0, 15.0, 20.0, 30.0, 40.0, 60.0, 80.0, 100.0, 130.0, 160.0, 200.0, 250.0];
        let t = std::time::Instant::now();
        let pts = hemopt::dynstiff::sweep(&hem, amp, &fs, &s).unwrap();
        for p in pts { println!("  f {:6.1} |K| {:8.1} kN/m  phi {:6.1}  cyc {:3} st {} xd {:.3} mm", p.frequency_hz, p.stiffness_n_per_m/1e3, p.loss_angle_deg, p.cycles, p.steady, p.x_d_peak_m*1e3); }
        println!("  {:?}", t.elapsed());
    }
}
