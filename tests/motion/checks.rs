//! Every trajectory check fires on a hand-made bad trajectory, at the right place, and
//! stays quiet on the good one it was made from.

use crate::common::{settings, SURFACE_Z};
use carvec::motion::{
    check, Issue, IssueKind, Location, Pose, Sample, SegmentKind, Thresholds, Trajectory,
};
use nalgebra::{UnitQuaternion, Vector3};

const P: f64 = 0.01;
const N: usize = 300;

fn mj(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * x * (10.0 + x * (-15.0 + 6.0 * x))
}

/// Home approach (0..100), cut 0 (100..150), travel to cut 1 (150..200), cut 1
/// (200..250), return home (250..=300); a slow minimum-jerk move 20 mm above the board.
fn good() -> Trajectory {
    let samples = (0..=N)
        .map(|n| {
            let t = n as f64 * P;
            let (kind, cut) = match n {
                0..=99 => (SegmentKind::Home, Some(0)),
                100..=149 => (SegmentKind::Cut, Some(0)),
                150..=199 => (SegmentKind::Travel, Some(1)),
                200..=249 => (SegmentKind::Cut, Some(1)),
                _ => (SegmentKind::Home, None),
            };
            let x = 0.4 + 0.1 * mj(t / 3.0);
            let q = UnitQuaternion::from_euler_angles(0.3, 0.2, 0.5 * mj(t / 3.0));
            Sample {
                t,
                pose: Pose::new(Vector3::new(x, 0.0, SURFACE_Z + 0.02), q),
                kind,
                cut,
                joints: [0.0; 7],
            }
        })
        .collect();
    Trajectory {
        period: P,
        samples,
        home: Pose::new(
            Vector3::new(0.4, 0.0, SURFACE_Z + 0.02),
            UnitQuaternion::identity(),
        ),
        segments: Vec::new(),
        arm: None,
    }
}

fn issues(t: &Trajectory) -> Vec<Issue> {
    check(t, &Thresholds::from_settings(&settings(None)))
}

fn find(issues: &[Issue], kind: IssueKind) -> &Issue {
    issues
        .iter()
        .find(|i| i.kind == kind)
        .unwrap_or_else(|| panic!("no `{}` in {issues:#?}", kind.name()))
}

fn kinds(issues: &[Issue]) -> Vec<IssueKind> {
    let mut k: Vec<IssueKind> = issues.iter().map(|i| i.kind).collect();
    k.dedup();
    k
}

fn rotate_z(s: &mut Sample, angle: f64) {
    s.pose.orientation = UnitQuaternion::from_euler_angles(0.0, 0.0, angle) * s.pose.orientation;
}

#[test]
fn the_good_trajectory_passes() {
    assert_eq!(issues(&good()), vec![]);
}

#[test]
fn non_finite() {
    let mut t = good();
    t.samples[120].pose.position.y = f64::NAN;
    let i = issues(&t);
    assert_eq!(kinds(&i), vec![IssueKind::NonFinite]);
    assert_eq!(i[0].location, Location::Cut { cut: 0 });
    assert_eq!(i[0].first_sample, 120);
}

#[test]
fn non_unit_quaternion() {
    let mut t = good();
    let q = t.samples[170].pose.orientation.into_inner() * 1.01;
    t.samples[170].pose.orientation = UnitQuaternion::new_unchecked(q);
    let i = issues(&t);
    assert_eq!(kinds(&i), vec![IssueKind::NonUnitQuaternion]);
    assert_eq!(
        i[0].location,
        Location::Travel {
            from: Some(0),
            to: Some(1)
        }
    );
    assert!((i[0].value - 1.01).abs() < 1e-9);
}

#[test]
fn quaternion_sign_flip() {
    let mut t = good();
    for s in &mut t.samples[210..220] {
        s.pose.orientation = UnitQuaternion::new_unchecked(-s.pose.orientation.into_inner());
    }
    let i = issues(&t);
    assert_eq!(kinds(&i), vec![IssueKind::QuaternionSignFlip]);
    assert_eq!(i.len(), 2, "into and out of the flipped run");
    assert_eq!(i[0].location, Location::Cut { cut: 1 });
    assert_eq!((i[0].first_sample, i[1].first_sample), (210, 220));
}

#[test]
fn position_jump() {
    let mut t = good();
    t.samples[30].pose.position.x += 0.02;
    let i = issues(&t);
    let jump = find(&i, IssueKind::PositionJump);
    assert_eq!(jump.location, Location::HomeApproach { to: Some(0) });
    assert_eq!((jump.first_sample, jump.count), (30, 2));
    assert!((jump.value - 0.02).abs() < 1e-3);
}

#[test]
fn orientation_jump() {
    let mut t = good();
    rotate_z(&mut t.samples[280], 10f64.to_radians());
    let i = issues(&t);
    let jump = find(&i, IssueKind::OrientationJump);
    assert_eq!(jump.location, Location::HomeReturn { from: Some(1) });
    assert!(
        (jump.value.to_degrees() - 10.0).abs() < 0.1,
        "{}",
        jump.value.to_degrees()
    );
}

#[test]
fn speed() {
    let mut t = good();
    for s in &mut t.samples {
        s.pose.position.x = 0.4 + 10.0 * mj(s.t / 3.0);
    }
    let i = issues(&t);
    let fast = find(&i, IssueKind::Speed);
    assert_eq!(fast.limit, 3.0);
    // One issue per place, the worst (1.875 * 10 m / 3 s) in the travel at mid-time.
    let worst = i
        .iter()
        .filter(|x| x.kind == IssueKind::Speed)
        .map(|x| x.value)
        .fold(0.0, f64::max);
    assert!(worst > 6.2 && worst < 6.3, "{worst}");
    assert!(!kinds(&i).contains(&IssueKind::Acceleration));
}

#[test]
fn acceleration() {
    let mut t = good();
    for s in &mut t.samples[100..150] {
        s.pose.position.z += 0.001 * (2.0 * std::f64::consts::PI * 20.0 * s.t).sin();
    }
    let i = issues(&t);
    assert!(!kinds(&i).contains(&IssueKind::Speed));
    let acc = find(&i, IssueKind::Acceleration);
    assert_eq!(acc.location, Location::Cut { cut: 0 });
    assert!(acc.value > 9.0);
}

#[test]
fn angular_speed() {
    let mut t = good();
    for s in &mut t.samples[150..] {
        let a = (3.0 * (s.t - 1.5)).min(1.5);
        rotate_z(s, a);
    }
    let i = issues(&t);
    let w = find(&i, IssueKind::AngularSpeed);
    assert_eq!(
        w.location,
        Location::Travel {
            from: Some(0),
            to: Some(1)
        }
    );
    assert!(w.value > 3.0 && w.value < 3.4, "{}", w.value);
    assert!(!kinds(&i).contains(&IssueKind::OrientationJump));
}

#[test]
fn angular_acceleration() {
    let mut t = good();
    for s in &mut t.samples {
        let a = 0.02 * (2.0 * std::f64::consts::PI * 10.0 * s.t).sin();
        rotate_z(s, a);
    }
    let i = issues(&t);
    assert!(!kinds(&i).contains(&IssueKind::AngularSpeed));
    assert!(find(&i, IssueKind::AngularAcceleration).value > 17.0);
}

#[test]
fn not_at_rest() {
    let mut t = good();
    for s in &mut t.samples {
        s.pose.position.x = 0.4 + 0.01 * s.t;
    }
    let i = issues(&t);
    assert_eq!(
        i.iter().map(|x| x.kind).collect::<Vec<_>>(),
        vec![IssueKind::NotAtRest; 2]
    );
    assert_eq!((i[0].first_sample, i[1].first_sample), (0, N));
    assert!(
        i[0].message()
            .starts_with("the program starts moving at 10.0 mm/s"),
        "{}",
        i[0].message()
    );
    assert!(i[1].message().starts_with("the program ends moving"));
}

#[test]
fn travel_through_board_and_too_deep() {
    let mut t = good();
    for s in &mut t.samples {
        s.pose.position.z = SURFACE_Z - 0.008;
    }
    let i = issues(&t);
    assert_eq!(
        kinds(&i),
        vec![
            IssueKind::TravelThroughBoard,
            IssueKind::TooDeep,
            IssueKind::TravelThroughBoard,
            IssueKind::TooDeep,
            IssueKind::TravelThroughBoard
        ]
    );
    let board: Vec<Location> = i
        .iter()
        .filter(|x| x.kind == IssueKind::TravelThroughBoard)
        .map(|x| x.location)
        .collect();
    assert_eq!(
        board,
        vec![
            Location::HomeApproach { to: Some(0) },
            Location::Travel {
                from: Some(0),
                to: Some(1)
            },
            Location::HomeReturn { from: Some(1) },
        ]
    );
    let deep = find(&i, IssueKind::TooDeep);
    assert_eq!(
        (deep.location, deep.first_sample, deep.count),
        (Location::Cut { cut: 0 }, 100, 50)
    );
    assert_eq!(deep.location.responsible_cut(), Some(0));
    assert!((deep.value - 0.008).abs() < 1e-12 && deep.limit == 0.0068);
    // Just above the clearance is fine; just below is not.
    let mut t = good();
    for s in &mut t.samples[150..200] {
        s.pose.position.z = SURFACE_Z + 0.0049;
    }
    let mut ok = good();
    for s in &mut ok.samples {
        s.pose.position.z = SURFACE_Z + 0.0051;
    }
    assert!(issues(&ok).is_empty());
    let i = issues(&t);
    assert!(i
        .iter()
        .any(|x| x.kind == IssueKind::TravelThroughBoard && x.count == 50));
}

#[test]
fn side_tilt_on_cut_paths_only() {
    // The good path's blade leans asin(sin 0.2) = 11.5° (pitch 0.2 rad), within 15°.
    let lean = |t: &mut Trajectory, r: std::ops::Range<usize>, pitch: f64| {
        for s in &mut t.samples[r] {
            let yaw = s.pose.orientation.euler_angles().2;
            s.pose.orientation = UnitQuaternion::from_euler_angles(0.3, pitch, yaw);
        }
    };
    let mut t = good();
    lean(&mut t, 0..N + 1, 20f64.to_radians());
    let i = issues(&t);
    let tilts: Vec<&Issue> = i.iter().filter(|x| x.kind == IssueKind::SideTilt).collect();
    let places: Vec<Location> = tilts.iter().map(|x| x.location).collect();
    // Travel and home moves may lean (the tool is in the air); cuts may not.
    assert_eq!(
        places,
        vec![Location::Cut { cut: 0 }, Location::Cut { cut: 1 }]
    );
    assert!(
        (tilts[0].value.to_degrees() - 20.0).abs() < 1e-9,
        "{tilts:?}"
    );
    assert!((tilts[0].limit.to_degrees() - 15.0).abs() < 1e-9);
    assert_eq!((tilts[0].first_sample, tilts[0].count), (100, 50));
    assert!(tilts[0].message().contains("tilts 20.0° to one side"));
    // Leaning the other way counts the same; just under the limit passes.
    let mut t = good();
    lean(&mut t, 0..N + 1, -16f64.to_radians());
    assert_eq!(kinds(&issues(&t)), vec![IssueKind::SideTilt]);
    let mut t = good();
    lean(&mut t, 0..N + 1, 14.9f64.to_radians());
    assert_eq!(issues(&t), vec![]);
}

#[test]
fn timing() {
    let mut t = good();
    t.samples[77].t += 0.003;
    let i = issues(&t);
    assert_eq!(kinds(&i), vec![IssueKind::Timing]);
    assert_eq!(i[0].first_sample, 77);
    let mut t = good();
    t.samples[78].t = t.samples[77].t;
    assert!(issues(&t)
        .iter()
        .any(|x| x.kind == IssueKind::Timing && x.first_sample == 78));
    let mut t = good();
    t.period = 0.0;
    assert_eq!(kinds(&issues(&t)), vec![IssueKind::Timing]);
}

#[test]
fn every_kind_has_a_name_and_a_lowercase_message() {
    let mut names: Vec<&str> = IssueKind::ALL.iter().map(|k| k.name()).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), IssueKind::ALL.len());
    let mut t = good();
    t.samples[150].pose.position.x = f64::NAN;
    t.samples[160].pose.position.x += 0.03;
    t.samples[260].pose.position.z = SURFACE_Z - 0.012;
    let i = issues(&t);
    let messages: Vec<String> = i
        .iter()
        .map(|x| format!("{}: {}", x.kind.name(), x.message()))
        .collect();
    for x in &i {
        let m = x.message();
        assert!(!m.ends_with('.'), "{m}");
        assert!(m.starts_with(|c: char| c.is_lowercase()), "{m}");
    }
    insta::assert_snapshot!(messages.join("\n"));
}

#[test]
fn runs_are_merged_across_the_parallel_chunks() {
    let n = 20_000;
    let samples: Vec<Sample> = (0..n)
        .map(|i| {
            let t = i as f64 * P;
            let z = if (8000..8500).contains(&i) {
                SURFACE_Z + 0.002
            } else {
                SURFACE_Z + 0.02
            };
            Sample {
                t,
                pose: Pose::new(
                    Vector3::new(0.4 + 0.1 * mj(t / 200.0), 0.0, z),
                    UnitQuaternion::identity(),
                ),
                kind: SegmentKind::Travel,
                cut: Some(1),
                joints: [0.0; 7],
            }
        })
        .collect();
    let t = Trajectory {
        period: P,
        samples,
        home: Pose::new(Vector3::new(0.4, 0.0, 0.0), UnitQuaternion::identity()),
        segments: Vec::new(),
        arm: None,
    };
    let i = issues(&t);
    let board: Vec<&Issue> = i
        .iter()
        .filter(|x| x.kind == IssueKind::TravelThroughBoard)
        .collect();
    assert_eq!(board.len(), 1, "{i:#?}");
    assert_eq!((board[0].first_sample, board[0].count), (8000, 500));
    assert_eq!(
        board[0].location,
        Location::Travel {
            from: None,
            to: Some(1)
        }
    );
    // The drop in and out is a jump at both ends, and nothing else is wrong.
    let jumps: Vec<usize> = i
        .iter()
        .filter(|x| x.kind == IssueKind::PositionJump)
        .map(|x| x.first_sample)
        .collect();
    assert_eq!(jumps, vec![8000, 8500]);
}
