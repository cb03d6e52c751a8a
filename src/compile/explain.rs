//! Explaining a compile, cut by cut: what `carvec explain` prints.
//!
//! Built on the per-cut stage ([`super::program::adapt_all`]) and not on the full
//! compile, so that a program whose motion checks fail can still be explained: the
//! explanation is about recognition and conditioning, which come before the path is
//! joined and checked. For every adapted cut it gathers where the cut was written, the
//! skill (recognised or forced), the posterior of every skill, the log-likelihood against
//! the library's training range and the out-of-distribution threshold, the adjustments
//! and the timing, what the joint planner says of it (its smallest joint margin, or the
//! error that stops it: planned apart from the checks, so a failing program is explained
//! too), and, for tools, the observations, the local frame and the conditioned mean
//! weights. The JSON form is documented in `docs/compile.md`.

use super::adapt::{local_frame, workpiece_frame, AdaptedCut};
use super::program::ood_threshold;
use super::program::DEFAULT_PERIOD;
use crate::drawing::Drawing;
use crate::motion::travel::MAX_STREAMED_SAMPLES;
use crate::motion::{self, CutPath, MotionConfig};
use crate::skills::SkillModel;
use crate::span::SourceMap;
use nalgebra::{Isometry3, Vector3};
use serde::Serialize;

/// Version of the explanation's JSON form (`docs/compile.md`).
pub const EXPLAIN_VERSION: u32 = 1;

/// Where a cut was written.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SourceRef {
    /// File name as given on the command line or in `use`.
    pub file: String,
    /// Line of the `cut` statement (1-based).
    pub line: usize,
    /// Column of the `cut` statement (1-based).
    pub column: usize,
}

/// One skill of the library with the figures a cut is judged against.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SkillFacts {
    /// Skill name.
    pub name: String,
    /// Mixing weight (prior probability).
    pub weight: f64,
    /// Smallest training log-likelihood (recognition form).
    pub training_min: f64,
    /// Largest training log-likelihood.
    pub training_max: f64,
    /// Below this log-likelihood a cut recognised as this skill is out of distribution.
    pub ood_threshold: f64,
    /// Mean drawn length of the skill's demonstrations (m).
    pub cut_length_mean: f64,
}

/// One skill's score for one cut.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Score {
    /// Skill name.
    pub skill: String,
    /// `log p(O | k)`, the exact joint marginal at the library's recognition sample count.
    pub log_likelihood: f64,
    /// `p(k | O)`.
    pub posterior: f64,
}

/// A frame: origin and unit axes, each a point or vector in metres.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Frame {
    /// Origin (m).
    pub origin: [f64; 3],
    /// Unit x-axis (across the start of the cut, to its right).
    pub x_axis: [f64; 3],
    /// Unit y-axis (along the start of the cut).
    pub y_axis: [f64; 3],
    /// Unit z-axis (up, the surface normal).
    pub z_axis: [f64; 3],
}

impl Frame {
    fn from_isometry(iso: &Isometry3<f64>) -> Frame {
        let v = |a: Vector3<f64>| [a.x, a.y, a.z];
        let r = iso.rotation;
        Frame {
            origin: v(iso.translation.vector),
            x_axis: v(r * Vector3::x()),
            y_axis: v(r * Vector3::y()),
            z_axis: v(r * Vector3::z()),
        }
    }
}

/// The cut's local frame in the workpiece (drawing) frame and in the robot base frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Frames {
    /// In workpiece coordinates (z = 0 on the board surface).
    pub workpiece: Frame,
    /// In the robot base frame (placed by the header's `workpiece`).
    pub base: Frame,
}

/// The observations conditioned on, in the cut's local frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObservationsOut {
    /// Phase `z_O` of each observation, `i / (m - 1)`.
    pub phase: Vec<f64>,
    /// Observed points `[x, y]` in the local frame (m).
    pub local: Vec<[f64; 2]>,
}

/// Everything `carvec explain` says about one cut.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CutFacts {
    /// Index of the cut in the drawing (0-based, program order).
    pub index: usize,
    /// Where the `cut` statement is.
    pub source: SourceRef,
    /// Patterns called to reach it, outermost first.
    pub call_chain: Vec<String>,
    /// The skill used.
    pub skill: String,
    /// True when the cut's `skill` override chose it.
    pub forced: bool,
    /// The skill recognition chose (the most probable one).
    pub recognised: String,
    /// Posterior of the skill used.
    pub posterior: f64,
    /// The most probable skill other than the one used, with its posterior.
    pub runner_up: Option<Score>,
    /// Log-likelihood under the skill used.
    pub log_likelihood: f64,
    /// Out of distribution: the recognised skill's log-likelihood is below its
    /// threshold (the W0701 warning).
    pub out_of_distribution: bool,
    /// Every skill's score, in library order.
    pub scores: Vec<Score>,
    /// Drawn length (m).
    pub length: f64,
    /// Deepest point of the adapted path below the surface (m, positive = below).
    pub depth: f64,
    /// `tool_tilt` (rad, positive = steeper).
    pub tool_tilt: f64,
    /// `plane_offset` (m, negative = deeper): the cut's, or the one solved for its
    /// `depth` or `width`.
    pub plane_offset: f64,
    /// The `depth` or `width` the cut asked for, the plane offset solved and the
    /// residual; `None` for a cut given its `plane_offset`.
    pub target: Option<crate::simulate::target::Solved>,
    /// Duration of the cut's path: approach, cut and retract (s).
    pub duration: f64,
    /// Time with the edge in the wood (s).
    pub cutting_time: f64,
    /// Largest distance in the board plane between the adapted cut and the drawing (m).
    pub deviation: f64,
    /// How many times longer the cutting segment was made to stay within the arm's
    /// limits (`None`: timed from the demonstrations or the cut's `speed`).
    pub slowed: Option<f64>,
    /// What the joint planner says about the cut.
    pub joints: JointFacts,
    /// The robot-program targets of the cut's own path at the default tolerance
    /// ([`crate::dialect::targets`]); `None` when the program was not planned.
    pub targets: Option<crate::dialect::CutTargets>,
    /// The cut's local frame.
    pub frame: Frames,
    /// The observations conditioned on (the cut's `samples`).
    pub observations: ObservationsOut,
    /// Conditioned (posterior) mean weights, `D · L` values, DoF-major as in the library.
    pub weights: Vec<f64>,
    /// The groove the carving simulation predicts (`docs/simulation.md`); `None` until
    /// [`crate::simulate::report::add_grooves`] fills it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub groove: Option<crate::simulate::Groove>,
    /// The spread of the groove over paths drawn from the cut's posterior
    /// (`docs/simulation.md`, "Uncertainty"); `None` without `--samples`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub uncertainty: Option<crate::simulate::uncertainty::Uncertainty>,
}

/// What the joint planner says about one cut (`status` in `--json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum JointFacts {
    /// The arm carries the cut's block.
    Planned {
        /// Smallest distance of any joint from its position limit along the block (rad).
        margin: f64,
        /// The joint with that margin (1-based, as in messages).
        joint: usize,
        /// How many times slower than adapted the planner made the cut (1: not slowed).
        slowdown: f64,
    },
    /// No posture carries the block: the error a compile reports at the cut.
    Failed {
        /// The diagnostic code (`E0740`–`E0748`).
        code: String,
        /// Its message.
        message: String,
    },
    /// Not planned: a cut did not adapt, or the program failed as a whole (for example a
    /// home pose out of reach), or another cut's failure stopped the planner first.
    NotPlanned,
}

/// Totals over the explained cuts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Cuts per skill used, in library order (skills with no cut are left out).
    pub cuts_per_skill: Vec<(String, usize)>,
    /// Sum of the cuts' path durations (s), travel not included.
    pub total_duration: f64,
    /// Sum of the cutting times (s).
    pub total_cutting_time: f64,
    /// Number of out-of-distribution cuts.
    pub out_of_distribution: usize,
    /// Number of cuts whose skill was forced.
    pub forced: usize,
    /// Number of cuts slowed down to stay within the arm's limits.
    pub slowed: usize,
    /// Cuts of the drawing that could not be adapted (see the diagnostics).
    pub not_adapted: Vec<usize>,
}

/// The whole explanation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Explanation {
    /// [`EXPLAIN_VERSION`].
    pub version: u32,
    /// The library's display name.
    pub library: String,
    /// State DoFs in weight order (`px py pz rx ry rz`).
    pub state_layout: Vec<String>,
    /// Basis functions per DoF (`L`).
    pub basis_count: usize,
    /// The library's skills.
    pub skills: Vec<SkillFacts>,
    /// The cuts that adapted, in program order.
    pub cuts: Vec<CutFacts>,
    /// Totals.
    pub summary: Summary,
    /// The cut order and the travel before and after reordering (set by `carvec
    /// explain`; the cuts above are in the order carved).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub travel: Option<super::order::OrderReport>,
    /// The carving simulation the grooves come from (set by `carvec explain`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub simulation: Option<crate::simulate::report::SimulationFacts>,
}

/// Gathers the explanation of the adapted `cuts` of `drawing` under `model`.
pub fn explain(
    drawing: &Drawing,
    sources: &SourceMap,
    model: &SkillModel,
    library: &str,
    cuts: &[AdaptedCut],
) -> Explanation {
    let lib = &model.library;
    let skills: Vec<SkillFacts> = lib
        .components
        .iter()
        .enumerate()
        .map(|(k, c)| SkillFacts {
            name: c.name.clone(),
            weight: c.weight,
            training_min: c.training_log_likelihood.min,
            training_max: c.training_log_likelihood.max,
            ood_threshold: ood_threshold(model, k),
            cut_length_mean: c.cut_length.mean,
        })
        .collect();
    let (joints, targets) = joint_facts(drawing, cuts);
    let facts: Vec<CutFacts> = cuts
        .iter()
        .zip(joints)
        .zip(targets)
        .map(|((a, j), t)| {
            let mut f = cut_facts(drawing, sources, model, &skills, a, j);
            f.targets = t;
            f
        })
        .collect();
    let mut per_skill = vec![0usize; skills.len()];
    for a in cuts {
        per_skill[a.component] += 1;
    }
    let adapted: Vec<usize> = cuts.iter().map(|a| a.index).collect();
    let summary = Summary {
        cuts_per_skill: skills
            .iter()
            .zip(&per_skill)
            .filter(|(_, &n)| n > 0)
            .map(|(s, &n)| (s.name.clone(), n))
            .collect(),
        total_duration: facts.iter().map(|c| c.duration).sum(),
        total_cutting_time: facts.iter().map(|c| c.cutting_time).sum(),
        out_of_distribution: facts.iter().filter(|c| c.out_of_distribution).count(),
        forced: facts.iter().filter(|c| c.forced).count(),
        slowed: facts.iter().filter(|c| c.slowed.is_some()).count(),
        not_adapted: (0..drawing.cuts.len())
            .filter(|i| adapted.binary_search(i).is_err())
            .collect(),
    };
    Explanation {
        version: EXPLAIN_VERSION,
        library: library.to_string(),
        state_layout: lib.state_layout.clone(),
        basis_count: lib.basis.count,
        skills,
        cuts: facts,
        summary,
        travel: None,
        simulation: None,
    }
}

/// The joint planner's facts for each adapted cut (in the order of `cuts`): the program
/// planned as `carvec FILE -o OUT` plans it, when every cut adapted; and each cut's
/// robot-program targets at the default tolerance, when it planned.
fn joint_facts(
    drawing: &Drawing,
    cuts: &[AdaptedCut],
) -> (Vec<JointFacts>, Vec<Option<crate::dialect::CutTargets>>) {
    let mut out = vec![JointFacts::NotPlanned; cuts.len()];
    let mut targets = vec![None; cuts.len()];
    if cuts.is_empty() || cuts.len() != drawing.cuts.len() {
        return (out, targets);
    }
    let mut config = MotionConfig::from_settings(&drawing.settings, DEFAULT_PERIOD);
    let paths: Vec<CutPath> = cuts.iter().map(|c| c.path.clone()).collect();
    let thresholds = motion::Thresholds::from_settings(&drawing.settings);
    match super::retime::planned(&paths, &mut config, &thresholds, MAX_STREAMED_SAMPLES) {
        Ok(super::retime::Planned {
            plan, trajectory, ..
        }) => {
            let reduced =
                crate::dialect::targets::reduce(&trajectory, &crate::dialect::Tolerance::default());
            for t in reduced.per_cut() {
                targets[t.cut] = Some(t);
            }
            let slowed = plan.slowed_cuts();
            for (cut, margin, joint) in plan.cut_margins() {
                let slowdown = slowed.iter().find(|s| s.0 == cut).map_or(1.0, |s| s.1);
                out[cut] = JointFacts::Planned {
                    margin,
                    joint: joint + 1,
                    slowdown,
                };
            }
        }
        Err(e) => {
            let diags = super::joint_checks::diagnostics(&e, drawing, &config.robot);
            if let motion::MotionError::Joints(failures) = &e {
                for (f, d) in failures.iter().zip(diags) {
                    if let motion::plan::JointFailure::Cut { cut, .. } = f {
                        out[*cut] = JointFacts::Failed {
                            code: d.code.id.to_string(),
                            message: d.message.clone(),
                        };
                    }
                }
            }
        }
    }
    (out, targets)
}

/// True when the adapted cut is out of distribution (the W0701 warning): its
/// recognised skill's log-likelihood is below that skill's [`ood_threshold`], or its
/// length is outside the skill's demonstrated lengths (see [`super::ood`]).
pub fn is_out_of_distribution(model: &SkillModel, a: &AdaptedCut) -> bool {
    let rec = &a.recognition;
    super::ood::assess(model, rec.best, rec.best_score().log_likelihood, a.shape()).is_out()
}

/// Where cut `i` of `drawing` was written.
pub fn source_ref(drawing: &Drawing, sources: &SourceMap, i: usize) -> SourceRef {
    let span = drawing.cuts[i].span;
    let file = sources.get(span.file);
    let (line, col) = file.line_col(span.start as usize);
    SourceRef {
        file: file.name.clone(),
        line: line + 1,
        column: col + 1,
    }
}

fn cut_facts(
    drawing: &Drawing,
    sources: &SourceMap,
    model: &SkillModel,
    skills: &[SkillFacts],
    a: &AdaptedCut,
    joints: JointFacts,
) -> CutFacts {
    let cut = &drawing.cuts[a.index];
    let rec = &a.recognition;
    let scores: Vec<Score> = rec
        .scores
        .iter()
        .zip(skills)
        .map(|(s, k)| Score {
            skill: k.name.clone(),
            log_likelihood: s.log_likelihood,
            posterior: s.posterior,
        })
        .collect();
    let runner_up = scores
        .iter()
        .enumerate()
        .filter(|(k, _)| *k != a.component)
        .max_by(|x, y| x.1.posterior.total_cmp(&y.1.posterior))
        .map(|(_, s)| s.clone());
    let workpiece = local_frame(&a.observations);
    let base = workpiece_frame(&drawing.settings) * workpiece;
    CutFacts {
        index: a.index,
        source: source_ref(drawing, sources, a.index),
        call_chain: cut.call_chain.iter().map(|f| f.pattern.clone()).collect(),
        skill: skills[a.component].name.clone(),
        forced: a.forced,
        recognised: skills[rec.best].name.clone(),
        posterior: rec.scores[a.component].posterior,
        runner_up,
        log_likelihood: rec.scores[a.component].log_likelihood,
        out_of_distribution: is_out_of_distribution(model, a),
        scores,
        length: a.length,
        depth: a.depth,
        tool_tilt: cut.overrides.tool_tilt,
        plane_offset: a.plane_offset,
        target: a.solved,
        duration: a.clock.duration(),
        cutting_time: a.clock.cut_end() - a.clock.cut_start(),
        deviation: a.deviation,
        slowed: a.slowed,
        joints,
        targets: None,
        frame: Frames {
            workpiece: Frame::from_isometry(&workpiece),
            base: Frame::from_isometry(&base),
        },
        observations: ObservationsOut {
            phase: a.observations.phase.clone(),
            local: a.observations.local.iter().map(|p| [p.x, p.y]).collect(),
        },
        weights: a.weights.iter().copied().collect(),
        groove: None,
        uncertainty: None,
    }
}
