//! What a search minimizes in one model, with everything its evaluations share,
//! computed once at the top and passed down: a [`Plan`].
//!
//! A plan holds the configuration, the design space, the scenarios its objective
//! runs (the run-up; for the two-duty objective also idle and the road, the
//! road's with model No. 1's body recorded for models No. 2 and No. 3) and the
//! baseline design's references (its run-up objective, idle measure and road
//! shake, its static deflection and the travel limit). Nothing is cached
//! anywhere else: a caller that needs the same references again keeps the plan.
//!
//! `duty.rs`: a design measured under every duty, the baseline's measures and
//! the value a constrained search minimises over them.
//!
//! The objectives ([`ObjectiveKind`], `docs/model.md` §20–21):
//!
//! - **paper**: the band-limited mean square of each model's signal over the
//!   run-up;
//! - **two-duty**: the run-up ratio `J/J₀` in the model, feasibility first,
//!   subject to the static travel and to neither low-speed ratio (idle, road)
//!   above 1 in that model ((D2) at ε = 1). Its baseline value is 1; an
//!   infeasible design's value is above every feasible one's
//!   (`crate::constrained`).

use hemopt_core::objective::improvement_percent;
use serde::Serialize;

use crate::config::{Config, DesignPoint, DesignSpace};
use crate::constrained::{decode, Decoded};
use crate::error::HemoptError;
use crate::models::{self, base, ModelKind};
use crate::scenario::{Duty, Scenario};

mod duty;
pub use duty::{duty_value, DutyBaseline, DutyDesign};

/// One evaluation of a plan, ready to run.
pub type Evaluation<'a, T = f64> = dyn Fn() -> Result<T, HemoptError> + Sync + 'a;

/// How a plan's or a study's evaluations are run: as they are (`&|e| e()`), or
/// through a caller's function that meters them or stops them early.
pub type Through<'a, T = f64> = dyn Fn(&Evaluation<'_, T>) -> Result<T, HemoptError> + Sync + 'a;

/// The level of the two-duty problem: neither low-speed ratio above 1.
pub const TWO_DUTY_LEVEL: f64 = 1.0;

/// The objective a search minimizes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ObjectiveKind {
    /// The paper's: the band-limited mean square of the model's signal during
    /// the run-up (model No. 1: driver-seat acceleration; No. 2 and 3: force to
    /// the ground).
    Paper,
    /// The run-up ratio with neither low-speed duty worse than the baseline's
    /// and the static travel, feasibility first.
    TwoDuty,
}

/// The names `--objective` takes.
pub const OBJECTIVE_NAMES: [&str; 2] = ["paper", "two-duty"];

impl ObjectiveKind {
    /// From its name (`field`: the option that gave it).
    pub fn parse(field: &str, text: &str) -> Result<Self, HemoptError> {
        match text.trim() {
            "paper" => Ok(ObjectiveKind::Paper),
            "two-duty" => Ok(ObjectiveKind::TwoDuty),
            other => Err(HemoptError::Input {
                field: field.into(),
                message: format!(
                    "`{other}` is not an objective: allowed {}",
                    OBJECTIVE_NAMES.join(", ")
                ),
            }),
        }
    }

    /// Its name in the outputs (`"paper"`, `"two-duty"`).
    pub fn name(self) -> &'static str {
        match self {
            ObjectiveKind::Paper => "paper",
            ObjectiveKind::TwoDuty => "two-duty",
        }
    }

    /// What it measures in model `kind`, in words with the unit.
    pub fn signal(self, kind: ModelKind) -> &'static str {
        match self {
            ObjectiveKind::Paper => kind.objective_signal(),
            ObjectiveKind::TwoDuty => {
                "run-up objective over the baseline's (J/J0, 1), with neither the idle nor the road duty worse than the baseline's and the static travel kept"
            }
        }
    }

    /// Its unit in model `kind`.
    pub fn unit(self, kind: ModelKind) -> &'static str {
        match self {
            ObjectiveKind::Paper => kind.objective_unit(),
            ObjectiveKind::TwoDuty => "1 (run-up J/J0, feasibility first)",
        }
    }

    /// Whether the value `j` is that of a design that meets the objective's
    /// constraints (always, for the paper's, when finite).
    pub fn meets(self, j: f64) -> bool {
        match self {
            ObjectiveKind::Paper => j.is_finite(),
            ObjectiveKind::TwoDuty => matches!(decode(j), Decoded::Feasible(_)),
        }
    }

    /// The improvement (%) of the value `j` over the baseline's `base`; a design
    /// that does not meet the two-duty constraints improves nothing (0 %: the
    /// baseline, which meets them, is kept).
    pub fn improvement_percent(self, base: f64, j: f64) -> f64 {
        if self == ObjectiveKind::Paper || self.meets(j) {
            improvement_percent(base, j)
        } else {
            0.0
        }
    }
}

/// The low-speed duties of a plan and the baseline's measures under them.
#[derive(Debug, Clone)]
struct LowSpeed {
    idle: Scenario,
    road: Scenario,
    /// The baseline's idle measure and road shake.
    refs: [f64; 2],
}

/// The scenarios a plan of `objective` runs, built without running anything:
/// what its work is estimated from, and what [`Plan::new`] runs.
#[derive(Debug, Clone)]
pub struct PlanRuns {
    /// The run-up.
    pub run_up: Scenario,
    /// Idle and the road (the two-duty objective).
    pub low: Option<(Scenario, Scenario)>,
}

impl PlanRuns {
    /// The scenarios of `objective` under `cfg`.
    pub fn new(cfg: &Config, objective: ObjectiveKind) -> Result<Self, HemoptError> {
        Ok(PlanRuns {
            run_up: Scenario::run_up(cfg)?,
            low: match objective {
                ObjectiveKind::Paper => None,
                ObjectiveKind::TwoDuty => Some((
                    Scenario::new(cfg, Duty::Idle)?,
                    Scenario::new(cfg, Duty::Road)?,
                )),
            },
        })
    }

    /// The runs of one evaluation.
    pub fn per_evaluation(&self) -> Vec<&Scenario> {
        let mut v = vec![&self.run_up];
        if let Some((i, r)) = &self.low {
            v.push(i);
            v.push(r);
        }
        v
    }
}

/// An objective in one model with its scenarios and references.
#[derive(Debug, Clone)]
pub struct Plan {
    cfg: Config,
    space: DesignSpace,
    kind: ModelKind,
    objective: ObjectiveKind,
    run_up: Scenario,
    /// The baseline's run-up objective `J₀`.
    runup_ref: f64,
    low: Option<LowSpeed>,
    /// The baseline's largest static mount deflection and the travel limit (mm).
    statics: (f64, f64),
}

impl Plan {
    /// The plan of `objective` in model `kind` under `cfg`, its references
    /// computed now.
    pub fn new(
        cfg: &Config,
        kind: ModelKind,
        objective: ObjectiveKind,
    ) -> Result<Self, HemoptError> {
        Plan::new_through(cfg, kind, objective, None, &|e| e())
    }

    /// [`Plan::new`] with each of its reference runs run through `through`; on
    /// the road, model No. 1's body is taken from `road` when it carries it (a
    /// plan of another model under the same configuration), else recorded.
    pub fn new_through(
        cfg: &Config,
        kind: ModelKind,
        objective: ObjectiveKind,
        road: Option<&Scenario>,
        through: &Through<'_>,
    ) -> Result<Self, HemoptError> {
        let space = cfg.design_space()?;
        let baseline = space.baseline();
        let PlanRuns { run_up, low } = PlanRuns::new(cfg, objective)?;
        let statics = crate::modes::statics::check_model(cfg, kind, &baseline)
            .map_err(HemoptError::Vehicle)?
            .map_or((0.0, f64::INFINITY), |s| {
                (s.max_deflection_mm, s.travel_limit_mm)
            });
        // On the road, models No. 2 and No. 3 stand on model No. 1's body:
        // another plan's record, or one made now.
        let low = match low {
            None => None,
            Some((idle, own_road)) => {
                let road = match road.filter(|r| r.base().is_some()) {
                    Some(r) => r.clone(),
                    None => own_road,
                };
                let road = if kind.feels_road_through_base() {
                    base::with_body(cfg, road)?
                } else {
                    road
                };
                Some((idle, road))
            }
        };
        let runup = || through(&|| Ok(models::measure(cfg, kind, &baseline, &run_up)?.objective));
        let (runup_ref, low) = match low {
            None => (runup()?, None),
            Some((idle, road)) => {
                let (j0, (i0, r0)) = rayon::join(runup, || {
                    rayon::join(
                        || through(&|| Ok(models::measure(cfg, kind, &baseline, &idle)?.wk_rms)),
                        || {
                            through(
                                &|| Ok(models::measure(cfg, kind, &baseline, &road)?.shake_mm()),
                            )
                        },
                    )
                });
                (
                    j0?,
                    Some(LowSpeed {
                        idle,
                        road,
                        refs: [i0?, r0?],
                    }),
                )
            }
        };
        let plan = Plan {
            cfg: cfg.clone(),
            space,
            kind,
            objective,
            run_up,
            runup_ref,
            low,
            statics,
        };
        plan.check_references()?;
        Ok(plan)
    }

    /// A positive reference for every ratio, or the error that names the one
    /// missing and what to check.
    fn check_references(&self) -> Result<(), HemoptError> {
        let context = || format!("model No. {}, the baseline design", self.kind.number());
        crate::error::check_reference(
            context(),
            "run-up objective",
            self.runup_ref,
            self.kind.objective_unit(),
            "single.force_fraction and the engine's configuration",
        )?;
        if let Some(l) = &self.low {
            for (what, unit, v) in [
                ("idle measure", self.kind.signal_unit(), l.refs[0]),
                ("road shake", "mm", l.refs[1]),
            ] {
                crate::error::check_reference(
                    context(),
                    what,
                    v,
                    unit,
                    "[idle] rpm, [road] class and obstacle, and the engine's configuration",
                )?;
            }
        }
        Ok(())
    }

    /// The configuration.
    pub fn cfg(&self) -> &Config {
        &self.cfg
    }
    /// The design space.
    pub fn space(&self) -> &DesignSpace {
        &self.space
    }
    /// The model.
    pub fn kind(&self) -> ModelKind {
        self.kind
    }
    /// The objective.
    pub fn objective(&self) -> ObjectiveKind {
        self.objective
    }
    /// The run-up scenario.
    pub fn run_up(&self) -> &Scenario {
        &self.run_up
    }
    /// The road scenario of a two-duty plan (with model No. 1's body for models
    /// No. 2 and No. 3).
    pub fn road(&self) -> Option<&Scenario> {
        self.low.as_ref().map(|l| &l.road)
    }
    /// The travel limit (mm).
    pub fn travel_limit_mm(&self) -> f64 {
        self.statics.1
    }

    /// The baseline design's run-up objective `J₀`.
    pub fn runup_reference(&self) -> f64 {
        self.runup_ref
    }

    /// The objective's value at the baseline design (the paper's: `J₀`; the
    /// two-duty: 1 when the baseline keeps its static travel).
    pub fn baseline_value(&self) -> f64 {
        match self.objective {
            ObjectiveKind::Paper => self.runup_ref,
            ObjectiveKind::TwoDuty => {
                duty_value(&self.baseline_design(), TWO_DUTY_LEVEL, self.statics.1)
            }
        }
    }

    /// The baseline as a search's incumbent at level `level` (none when the
    /// design box leaves it out): every ratio 1 and its value there.
    pub fn incumbent(&self, level: f64) -> Option<crate::search::Found> {
        let ones = self.space.baseline().ratios();
        self.space.contains(&ones).then(|| crate::search::Found {
            x: ones,
            f: match self.objective {
                ObjectiveKind::Paper => self.runup_ref,
                ObjectiveKind::TwoDuty => {
                    duty_value(&self.baseline_design(), level, self.statics.1)
                }
            },
        })
    }

    /// The baseline design measured under every duty: every ratio 1.
    pub fn baseline_design(&self) -> DutyDesign {
        let (deflection, limit) = self.statics;
        DutyDesign {
            ratios: self.space.baseline().ratios(),
            runup_ratio: 1.0,
            idle_ratio: 1.0,
            road_ratio: 1.0,
            static_deflection_mm: deflection,
            feasible: deflection <= limit,
        }
    }

    /// The baseline in the user's terms.
    pub fn baseline(&self) -> DutyBaseline {
        let [i0, r0] = self.low.as_ref().map_or([f64::NAN; 2], |l| l.refs);
        DutyBaseline {
            runup_objective: self.runup_ref,
            objective_unit: self.kind.objective_unit(),
            idle_seat_wk_rms_m_s2: i0,
            road_shake_rms_mm: r0,
            static_deflection_mm: self.statics.0,
            travel_limit_mm: self.statics.1,
        }
    }

    /// The objective's value for the design of ratios `x`.
    pub fn value_at(&self, x: &[f64]) -> Result<f64, HemoptError> {
        self.value(&self.space.point("design", x)?)
    }

    /// The objective's value for `design`.
    pub fn value(&self, design: &DesignPoint) -> Result<f64, HemoptError> {
        match self.objective {
            ObjectiveKind::Paper => {
                Ok(models::measure(&self.cfg, self.kind, design, &self.run_up)?.objective)
            }
            ObjectiveKind::TwoDuty => Ok(duty_value(
                &self.duty_design(design)?,
                TWO_DUTY_LEVEL,
                self.statics.1,
            )),
        }
    }

    /// `design` under every duty: its static check, then, when it keeps its
    /// travel, its three ratios (the run-up and the two low-speed duties side by
    /// side). A plan of the paper's objective has no low-speed duties: refused.
    pub fn duty_design(&self, design: &DesignPoint) -> Result<DutyDesign, HemoptError> {
        let Some(low) = &self.low else {
            return Err(HemoptError::Input {
                field: "--objective".into(),
                message:
                    "the paper's objective measures the run-up only: give --objective two-duty"
                        .into(),
            });
        };
        let (cfg, kind) = (&self.cfg, self.kind);
        let statics =
            crate::modes::statics::check_model(cfg, kind, design).map_err(HemoptError::Vehicle)?;
        let deflection = statics.as_ref().map_or(0.0, |s| s.max_deflection_mm);
        let feasible = statics.as_ref().is_none_or(|s| s.feasible);
        let (mut runup, mut idle, mut road) = (f64::NAN, f64::NAN, f64::NAN);
        if feasible {
            let (r, (i, s)) = rayon::join(
                || models::measure(cfg, kind, design, &self.run_up),
                || {
                    rayon::join(
                        || models::measure(cfg, kind, design, &low.idle),
                        || models::measure(cfg, kind, design, &low.road),
                    )
                },
            );
            runup = r?.objective / self.runup_ref;
            idle = i?.wk_rms / low.refs[0];
            road = s?.shake_mm() / low.refs[1];
        }
        Ok(DutyDesign {
            ratios: design.ratios(),
            runup_ratio: runup,
            idle_ratio: idle,
            road_ratio: road,
            static_deflection_mm: deflection,
            feasible,
        })
    }
}
