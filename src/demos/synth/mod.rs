//! Synthetic carving demonstrations: the data set the built-in skill library is learned
//! from, generated because the study's recordings were not published.
//!
//! The study's four families and counts ([`Family`]: 25 short and 25 long straight cuts,
//! 39 counter-clockwise and 35 clockwise arcs; 124 in all, although the study says 129),
//! each demonstration a full kinesthetic recording: still start, approach from above,
//! entry, the cut with its depth and angle profile, lift-out, retract, still end
//! ([`motion`]), drawn from a model of the carver ([`model`]), placed on the board at a
//! random position and heading that the FR3 with its gouge fixture can hold at every pose
//! ([`place`]), with sensor noise ([`noise`]), written in the real input formats
//! ([`write`]). Each demonstration draws from its own ChaCha8 stream of the seed, so the
//! output bytes depend only on the seed and the configuration.

pub mod model;
pub mod motion;
pub mod noise;
pub mod path;
pub mod place;
pub mod write;

pub use model::{CarverModel, CarverParams};
pub use motion::{LocalPose, Motion};
pub use noise::SensorNoise;
pub use path::{CutPath, Family, PathRanges};
pub use place::{Board, Placement};
pub use write::{format_name, metadata, to_demonstration, write_set};

use crate::robot::{GougeFixture, Joints};
use nalgebra::Isometry3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// Version of the generator's model; bump it whenever the same seed gives other bytes.
pub const GENERATOR_VERSION: u32 = 2;

/// Everything that determines a generated set.
#[derive(Debug, Clone, PartialEq)]
pub struct SynthConfig {
    /// The seed of every random draw.
    pub seed: u64,
    /// Recording rate of the written files (Hz, 1 to 1000).
    pub rate: f64,
    /// Number of demonstrations per family, in [`Family::ALL`] order.
    pub counts: [usize; 4],
    /// The carver.
    pub model: CarverModel,
    /// The families' drawn cuts.
    pub ranges: PathRanges,
    /// The board and the reachability margin.
    pub board: Board,
    /// The gouge's mounting on the flange.
    pub fixture: GougeFixture,
    /// Sensor noise on the recorded poses.
    pub noise: SensorNoise,
    /// Placements tried per demonstration before giving up.
    pub max_attempts: usize,
}

impl SynthConfig {
    /// The study's data set with DESIGN.md's defaults, for a seed.
    pub fn study(seed: u64) -> SynthConfig {
        SynthConfig {
            seed,
            rate: 50.0,
            counts: Family::ALL.map(Family::study_count),
            model: CarverModel::default(),
            ranges: PathRanges::default(),
            board: Board::default(),
            fixture: GougeFixture::default(),
            noise: SensorNoise::default(),
            max_attempts: 400,
        }
    }
}

/// One generated demonstration.
#[derive(Debug, Clone)]
pub struct SynthDemo {
    /// Its family (the skill label).
    pub family: Family,
    /// 1-based number within the family.
    pub number: usize,
    /// The drawn cut in its own frame.
    pub path: CutPath,
    /// Where it was placed on the board.
    pub placement: Placement,
    /// The carver's parameters of this demonstration.
    pub params: CarverParams,
    /// Placements drawn until one was holdable (1 = the first).
    pub attempts: usize,
    /// How many of those lay on the board but could not be held by the arm.
    pub unholdable: usize,
    /// Time stamps (s), from 0 at the recording rate.
    pub times: Vec<f64>,
    /// The poses the arm held (`O_T_EE`, base frame, m).
    pub clean: Vec<Isometry3<f64>>,
    /// The poses as recorded, with sensor noise.
    pub poses: Vec<Isometry3<f64>>,
    /// The arm's joints at each clean pose.
    pub joints: Vec<Joints>,
}

impl SynthDemo {
    /// The file stem, e.g. `arc_cw_007`.
    pub fn stem(&self) -> String {
        format!("{}_{:03}", self.family.name(), self.number)
    }
}

/// A generated set and how it was made.
#[derive(Debug, Clone)]
pub struct SynthSet {
    /// The configuration it was generated with.
    pub config: SynthConfig,
    /// The demonstrations, family by family in [`Family::ALL`] order.
    pub demos: Vec<SynthDemo>,
}

/// Why a set could not be generated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SynthError {
    /// A configuration value outside its range.
    #[error("invalid `{name}`: {message}")]
    Config {
        /// The offending setting.
        name: &'static str,
        /// What is wrong.
        message: String,
    },
    /// No placement of a demonstration was holdable by the arm.
    #[error("no holdable placement for `{stem}` in {attempts} attempts")]
    Unreachable {
        /// The demonstration.
        stem: String,
        /// Attempts made.
        attempts: usize,
    },
}

fn validate(cfg: &SynthConfig) -> Result<(), SynthError> {
    let bad = |name, message: &str| {
        Err(SynthError::Config {
            name,
            message: message.to_string(),
        })
    };
    if !(cfg.rate.is_finite() && (1.0..=1000.0).contains(&cfg.rate)) {
        return bad("rate", "the recording rate must be between 1 and 1000 Hz");
    }
    let n = cfg.noise;
    let sane = |sd: f64| sd.is_finite() && sd >= 0.0;
    if !(sane(n.position_sd) && sane(n.rotation_sd)) {
        return bad(
            "noise",
            "noise standard deviations must be finite and non-negative",
        );
    }
    if cfg.max_attempts == 0 {
        return bad("max_attempts", "at least one placement attempt is needed");
    }
    Ok(())
}

/// The random stream of demonstration `global` (its position in the whole set);
/// `part` 0 draws the cut, the carver and the placement, 1 the sensor noise.
fn stream(seed: u64, global: usize, part: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(2 * global as u64 + part);
    rng
}

/// Generates one demonstration.
pub fn generate_one(
    cfg: &SynthConfig,
    family: Family,
    number: usize,
    global: usize,
) -> Result<SynthDemo, SynthError> {
    let mut rng = stream(cfg.seed, global, 0);
    let path = CutPath::draw(family, &cfg.ranges, &mut rng);
    let params = cfg.model.draw(&path, &mut rng);
    let motion = Motion::new(path, params);
    let n = (motion.duration() * cfg.rate).floor() as usize + 1;
    let times: Vec<f64> = (0..n).map(|k| k as f64 / cfg.rate).collect();
    let local: Vec<LocalPose> = times.iter().map(|&t| motion.pose_at(t)).collect();
    let stem = format!("{}_{:03}", family.name(), number);
    let mut unholdable = 0;
    for attempt in 1..=cfg.max_attempts {
        let placement = Placement::draw(&cfg.board, &mut rng);
        if !placement.on_board(&path, &cfg.board) {
            continue;
        }
        let clean: Vec<_> = local
            .iter()
            .map(|lp| placement.tool_pose(lp, &cfg.board))
            .collect();
        if let Some(joints) = place::holdable(&clean, &cfg.fixture, &cfg.board, cfg.rate) {
            let poses = cfg.noise.apply(&clean, &mut stream(cfg.seed, global, 1));
            return Ok(SynthDemo {
                family,
                number,
                path,
                placement,
                params,
                attempts: attempt,
                unholdable,
                times,
                clean,
                poses,
                joints,
            });
        }
        unholdable += 1;
    }
    Err(SynthError::Unreachable {
        stem,
        attempts: cfg.max_attempts,
    })
}

/// Generates the whole set (in parallel; the result does not depend on the thread count).
pub fn generate(cfg: &SynthConfig) -> Result<SynthSet, SynthError> {
    validate(cfg)?;
    let mut jobs = Vec::new();
    for (fi, family) in Family::ALL.iter().enumerate() {
        for number in 1..=cfg.counts[fi] {
            jobs.push((*family, number));
        }
    }
    let demos = jobs
        .par_iter()
        .enumerate()
        .map(|(global, &(family, number))| generate_one(cfg, family, number, global))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(SynthSet {
        config: cfg.clone(),
        demos,
    })
}
