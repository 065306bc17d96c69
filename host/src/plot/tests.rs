//! The charts' layout and labels, checked on rendered SVG text.

#![allow(clippy::unwrap_used)]
use super::*;

fn panel(log_x: bool, series: Vec<Series>) -> Panel {
    Panel {
        title: "t".into(),
        x_label: "x".into(),
        y_label: "y".into(),
        log_x,
        series,
    }
}

#[test]
fn every_point_lies_inside_the_padded_axes() {
    let pts = vec![(1.0, -2.0), (250.0, 7.0), (10.0, f64::NAN)];
    for log in [false, true] {
        let p = panel(log, vec![Series::marks("m", pts.clone())]);
        let ((x0, x1), (y0, y1), is_log) = ranges(&p);
        assert_eq!(is_log, log);
        for &(x, y) in pts.iter().filter(|p| p.1.is_finite()) {
            assert!(
                x0 < x && x < x1 && y0 < y && y < y1,
                "{x}, {y} in {x0}..{x1}, {y0}..{y1}"
            );
        }
        // Padded by PAD of the span (of the decades on a log axis).
        let (lo, hi) = if log {
            (x0.log10(), x1.log10())
        } else {
            (x0, x1)
        };
        let (a, b) = if log {
            (0.0, 250f64.log10())
        } else {
            (1.0, 250.0)
        };
        assert!(((a - lo) / (b - a) - PAD).abs() < 1e-12);
        assert!(((hi - b) / (b - a) - PAD).abs() < 1e-12);
    }
    // A single point still gets a range around it.
    let ((x0, x1), (y0, y1), _) = ranges(&panel(false, vec![Series::marks("m", vec![(0.0, 5.0)])]));
    assert!(x0 < 0.0 && x1 > 0.0 && y0 < 5.0 && y1 > 5.0);
}

#[test]
fn the_legend_is_below_the_axes_and_grows_the_panel() {
    let one = render_svg(&[panel(
        false,
        vec![Series::line("a", vec![(0.0, 0.0), (1.0, 1.0)])],
    )])
    .unwrap();
    let many: Vec<Series> = (0..7)
        .map(|k| {
            Series::line(
                format!("a rather long legend entry number {k}"),
                vec![(0.0, k as f64), (1.0, 1.0)],
            )
        })
        .collect();
    let two = render_svg(&[panel(false, many)]).unwrap();
    let height = |svg: &str| -> u32 {
        let h = svg.split("height=\"").nth(1).unwrap();
        h[..h.find('"').unwrap()].parse().unwrap()
    };
    assert!(
        height(&two) > height(&one) + 3 * LEGEND_ROW as u32,
        "{} vs {}",
        height(&two),
        height(&one)
    );
    // Each entry's text lies below the axes' area.
    for k in 0..7 {
        let at = two.find(&format!("number {k}\n</text>")).unwrap();
        let tag = &two[two[..at].rfind("<text").unwrap()..at];
        let y: f64 = tag
            .split("y=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!(y > CHART_HEIGHT as f64, "entry {k} at y = {y}");
    }
    // A single series has no legend: its title names it.
    assert!(!one.contains(">\na\n</text>"));
}

#[test]
fn colours_pair_the_kth_line_with_the_kth_marks_unless_given() {
    let s = vec![
        Series::line("model A", vec![]),
        Series::line("model B", vec![]),
        Series::marks("measured A", vec![]),
        Series::marks("measured B", vec![]),
        Series::highlight("baseline", vec![]),
        Series::marks("cloud", vec![]).color(GREY),
    ];
    let c = colors(&s);
    assert_eq!(c[0], c[2]);
    assert_eq!(c[1], c[3]);
    assert_ne!(c[0], c[1]);
    assert_eq!(c[4], PALETTE[0]);
    assert_eq!(c[5], PALETTE[GREY]);
}

#[test]
fn grids_end_exactly_at_their_ends() {
    let g = log_grid(1.0, 250.0, 200);
    assert_eq!((g.len(), g[0], g[199]), (200, 1.0, 250.0));
    assert!(g.windows(2).all(|w| w[1] > w[0]));
    let r = (g[1] / g[0] - g[100] / g[99]).abs();
    assert!(r < 1e-12);
    let l = linear_grid(-1.0, 3.0, 5);
    assert_eq!(l, [-1.0, 0.0, 1.0, 2.0, 3.0]);
}

#[test]
fn only_an_svg_file_name_passes() {
    for ok in ["p.svg", "dir/P.SVG", "a.b.svg"] {
        assert!(check_svg_path("--out", Path::new(ok)).is_ok(), "{ok}");
    }
    for bad in ["p.png", "p", "p.svg.csv", "dir/", "svg"] {
        let e = check_svg_path("--out", Path::new(bad))
            .unwrap_err()
            .to_string();
        assert!(e.contains("--out") && e.contains(".svg"), "{bad}: {e}");
    }
}

#[test]
fn ticks_carry_the_decimals_their_spacing_needs() {
    assert_eq!(decimals(1000.0), 0);
    assert_eq!(decimals(1.0), 1);
    assert_eq!(decimals(0.05), 3);
    assert_eq!(log_tick(100.0), "100");
    assert_eq!(log_tick(2.0), "2");
    assert_eq!(log_tick(0.5), "0.5");
}
