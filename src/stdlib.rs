//! The carve standard library, embedded in the binary (`use ... from "std/rope"`).
