//! Demonstrations: reading recorded carving motions, preparing them for learning, and
//! generating the synthetic set the built-in library is learned from.
