//! Compile: from a drawing to a robot trajectory.
//!
//! [`adapt`] turns each drawn cut into a timed 6-DoF path in the robot base frame using
//! the skill library; [`crate::motion`] joins the paths with travel moves, samples and
//! checks them, and writes the output; [`checks`] turns the check issues into
//! diagnostics, one stable code per kind, and [`retime`] plans cuts again slower whose
//! written joints move too fast. [`explain`] describes the adapted cuts for
//! `carvec explain`; [`posterior`] makes a path of any weight vector as [`adapt`] makes
//! the mean's, and draws weights from a cut's posterior. [`stream`] compiles straight
//! into a line-format file block by block (bounded memory for programs of any length).

pub mod adapt;
pub mod checks;
pub mod distribution;
pub mod explain;
pub mod joint_checks;
pub mod ood;
pub mod order;
pub mod posterior;
pub mod program;
pub mod retime;
pub mod stream;
pub mod timing;
