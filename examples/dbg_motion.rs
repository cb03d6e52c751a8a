#[path = "../tests/motion_common/mod.rs"]
mod motion_common;
use carvec::motion::*;
fn main() {
    let c = motion_common::cut_path(0, [0.35, 0.0], 0.0, 0.01, 0.0, 60);
    let cfg = MotionConfig::from_settings(&motion_common::settings(None), 0.01);
    let t = build(&[c.clone()], &cfg).unwrap();
    for s in &t.segments { println!("{:?}", s); }
    let s = &t.samples;
    for n in 140..165 {
        let w = rotation_vector(&(s[n].pose.orientation * s[n-1].pose.orientation.inverse())) / 0.01;
        println!("{n} {:.3} {:?} {:?} {:.4?} {:.4?}", s[n].t, s[n].kind, s[n].cut, s[n].pose.position.as_slice(), w.as_slice());
    }
    println!("cut dur {}", c.duration());
}
