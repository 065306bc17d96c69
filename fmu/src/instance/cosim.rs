//! The Co-Simulation interface of an [`Instance`]: input derivatives at a
//! communication point, output derivatives, and `fmi2DoStep` through the
//! core's Rodas4.

// The rest of `Instance`, split by interface: everything of its module.
use super::*;

impl Instance {
    /// `fmi2SetRealInputDerivatives`: the `order`-th derivative (1 to 3) of `x`
    /// or `v` at the current communication point.
    pub fn set_input_derivative(&mut self, vr: u32, order: i32, value: f64) -> Outcome<()> {
        self.require_kind("fmi2SetRealInputDerivatives", Kind::CoSimulation)?;
        self.require("fmi2SetRealInputDerivatives", &SETTABLE_INPUT)?;
        let path = match Var::real(vr) {
            Some(Var::Input(0)) => &mut self.now.x,
            Some(Var::Input(_)) => &mut self.now.v,
            _ => {
                return refuse(format!(
                    "fmi2SetRealInputDerivatives: value reference {vr} is not an input (x, v)"
                ))
            }
        };
        if !value.is_finite() {
            return refuse(format!(
                "fmi2SetRealInputDerivatives: {value} is not a finite number"
            ));
        }
        let Some(slot) = usize::try_from(order)
            .ok()
            .and_then(|o| o.checked_sub(1))
            .and_then(|o| path.der.get_mut(o))
        else {
            return refuse(format!(
                "fmi2SetRealInputDerivatives: order {order}: allowed 1, 2 or 3"
            ));
        };
        *slot = value;
        Ok(())
    }

    /// `fmi2GetRealOutputDerivatives`: the first time derivative of a force, a
    /// state or a derivative along the inputs' paths and the fluid's motion.
    pub fn output_derivative(&self, vr: u32, order: i32) -> Outcome<f64> {
        self.require_kind("fmi2GetRealOutputDerivatives", Kind::CoSimulation)?;
        self.require(
            "fmi2GetRealOutputDerivatives",
            &[Mode::StepComplete, Mode::Terminated],
        )?;
        if order != 1 {
            return refuse(format!(
                "fmi2GetRealOutputDerivatives: order {order}: the FMU gives the first derivative only"
            ));
        }
        let hem = self.now.values.hem();
        let p = self.point();
        let mut rate = [0.0; N_KNOWN];
        rate[0] = self.now.x.rate(0.0);
        rate[1] = self.now.v.rate(0.0);
        rate[2..].copy_from_slice(&crate::model::derivatives(hem, &p));
        let row = Var::real(vr)
            .and_then(|v| Gradients::at(hem, &p).of(v))
            .ok_or_else(|| {
                Refusal(format!(
                    "fmi2GetRealOutputDerivatives: value reference {vr} is not a force, state or derivative"
                ))
            })?;
        Ok(row.iter().zip(rate).map(|(a, b)| a * b).sum())
    }

    /// `fmi2DoStep`: the fluid integrated by Rodas4 (error-controlled, steps
    /// cut to land on the communication point) from `t` over `h`, driven by
    /// `v` along its path; `x` and `v` then take their paths' values at the new
    /// point and their derivatives are cleared.
    pub fn do_step(&mut self, t: f64, h: f64) -> Outcome<()> {
        self.require_kind("fmi2DoStep", Kind::CoSimulation)?;
        self.require("fmi2DoStep", &[Mode::StepComplete])?;
        if !(h.is_finite() && h >= 0.0) {
            return refuse(format!(
                "fmi2DoStep: communicationStepSize = {h} s: must be a finite number ≥ 0"
            ));
        }
        let now = self.now.time;
        if !t.is_finite() || (t - now).abs() > 1e-9 * now.abs().max(1.0) {
            return refuse(format!(
                "fmi2DoStep: currentCommunicationPoint = {t} s is not the FMU's time {now} s"
            ));
        }
        let end = t + h;
        if h == 0.0 {
            return Ok(());
        }
        let mut integrator = match self.now.integrator {
            Some(i) => i,
            None => self.integrator()?,
        };
        integrator.restart();
        let sys = Driven {
            hem: self.now.values.hem(),
            t0: t,
            v: self.now.v,
        };
        let mut tt = t;
        let mut y = self.now.s;
        integrator
            .advance(&sys, &mut tt, &mut y, end)
            .map_err(|e| {
                Refusal(format!(
                    "fmi2DoStep from t = {t} s over {h:e} s: Rodas4 failed: {e} ({}); the state stays at t = {t} s",
                    state_names()
                ))
            })?;
        self.now.s = y;
        self.now.time = end;
        self.now.integrator = Some(integrator);
        for path in [&mut self.now.x, &mut self.now.v] {
            *path = InputPath {
                value: path.at(h),
                der: [0.0; 3],
            };
        }
        Ok(())
    }

    fn integrator(&self) -> Outcome<Rodas4> {
        let [cs_rtol, cs_atol] = self.now.values.solver();
        let rtol = self.now.tolerance.unwrap_or(cs_rtol);
        let atol = self.nominals.map(|n| n * cs_atol);
        let tol = Tolerances::new(rtol, atol, H_MIN_S, 1.0)
            .map_err(|e| Refusal(format!("the Co-Simulation tolerances: {e}")))?
            .with_max_steps(MAX_STEPS_PER_DO_STEP);
        Ok(Rosenbrock::adaptive(RosenbrockMethod::Rodas4, tol).with_dense_output(false))
    }
}
