//! Physical units and dimensions.
//!
//! Values carry a [`Dim`]: exponents of length, angle and time. Numbers are stored in
//! SI base units (metres, radians, seconds). A unit suffix (`12mm`, `90deg`, `60mm/s`)
//! converts at the literal; a plain number has no dimension and is taken in the
//! program's `units` only where a length is expected (see `docs/language/units.md`).

use serde::Serialize;
use std::fmt;

/// A unit suffix as written after a number.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum Unit {
    /// millimetre
    Mm,
    /// centimetre
    Cm,
    /// metre
    M,
    /// inch
    In,
    /// degree
    Deg,
    /// radian
    Rad,
    /// second
    S,
    /// millisecond
    Ms,
    /// millimetre per second
    MmPerS,
    /// centimetre per second
    CmPerS,
    /// metre per second
    MPerS,
    /// inch per second
    InPerS,
    /// millimetre per minute
    MmPerMin,
}

impl Unit {
    /// Every unit with its spelling, longest spellings first where prefixes overlap.
    pub const ALL: &'static [(Unit, &'static str)] = &[
        (Unit::MmPerMin, "mm/min"),
        (Unit::MmPerS, "mm/s"),
        (Unit::CmPerS, "cm/s"),
        (Unit::MPerS, "m/s"),
        (Unit::InPerS, "in/s"),
        (Unit::Mm, "mm"),
        (Unit::Ms, "ms"),
        (Unit::Cm, "cm"),
        (Unit::M, "m"),
        (Unit::In, "in"),
        (Unit::Deg, "deg"),
        (Unit::Rad, "rad"),
        (Unit::S, "s"),
    ];

    /// The suffix as written.
    pub fn as_str(self) -> &'static str {
        Unit::ALL
            .iter()
            .find(|(u, _)| *u == self)
            .map(|(_, s)| *s)
            .expect("every unit is listed")
    }

    /// Parses a suffix.
    pub fn parse(s: &str) -> Option<Unit> {
        Unit::ALL.iter().find(|(_, t)| *t == s).map(|(u, _)| *u)
    }

    /// The dimension of a quantity in this unit.
    pub fn dim(self) -> Dim {
        match self {
            Unit::Mm | Unit::Cm | Unit::M | Unit::In => Dim::LENGTH,
            Unit::Deg | Unit::Rad => Dim::ANGLE,
            Unit::S | Unit::Ms => Dim::TIME,
            Unit::MmPerS | Unit::CmPerS | Unit::MPerS | Unit::InPerS | Unit::MmPerMin => Dim::SPEED,
        }
    }

    /// The factor converting a value in this unit to SI base units.
    pub fn to_si(self) -> f64 {
        match self {
            Unit::Mm | Unit::MmPerS => 1e-3,
            Unit::Cm | Unit::CmPerS => 1e-2,
            Unit::M | Unit::MPerS | Unit::Rad | Unit::S => 1.0,
            Unit::In | Unit::InPerS => 0.0254,
            Unit::Deg => std::f64::consts::PI / 180.0,
            Unit::Ms => 1e-3,
            Unit::MmPerMin => 1e-3 / 60.0,
        }
    }

    /// True for units of length (the ones `units` accepts).
    pub fn is_length(self) -> bool {
        self.dim() == Dim::LENGTH
    }
}

impl fmt::Display for Unit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Exponents of length, angle and time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub struct Dim {
    /// Exponent of length.
    pub length: i8,
    /// Exponent of angle.
    pub angle: i8,
    /// Exponent of time.
    pub time: i8,
}

impl Dim {
    /// A plain number.
    pub const NONE: Dim = Dim::new(0, 0, 0);
    /// A length.
    pub const LENGTH: Dim = Dim::new(1, 0, 0);
    /// An angle.
    pub const ANGLE: Dim = Dim::new(0, 1, 0);
    /// A duration.
    pub const TIME: Dim = Dim::new(0, 0, 1);
    /// A speed (length per time).
    pub const SPEED: Dim = Dim::new(1, 0, -1);

    /// A dimension with the given exponents.
    pub const fn new(length: i8, angle: i8, time: i8) -> Dim {
        Dim {
            length,
            angle,
            time,
        }
    }

    /// The dimension of a product.
    pub fn times(self, o: Dim) -> Dim {
        Dim::new(
            self.length + o.length,
            self.angle + o.angle,
            self.time + o.time,
        )
    }

    /// The dimension of a quotient.
    pub fn per(self, o: Dim) -> Dim {
        Dim::new(
            self.length - o.length,
            self.angle - o.angle,
            self.time - o.time,
        )
    }

    /// The dimension of a square root, if every exponent is even.
    pub fn sqrt(self) -> Option<Dim> {
        if self.length % 2 == 0 && self.angle % 2 == 0 && self.time % 2 == 0 {
            Some(Dim::new(self.length / 2, self.angle / 2, self.time / 2))
        } else {
            None
        }
    }

    /// True for a plain number.
    pub fn is_none(self) -> bool {
        self == Dim::NONE
    }
}

impl fmt::Display for Dim {
    /// Names a maker understands: `length`, `angle`, `number`, `speed`, else `length^2` style.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Dim::NONE => return f.write_str("number"),
            Dim::LENGTH => return f.write_str("length"),
            Dim::ANGLE => return f.write_str("angle"),
            Dim::TIME => return f.write_str("duration"),
            Dim::SPEED => return f.write_str("speed"),
            _ => {}
        }
        let mut parts = Vec::new();
        for (name, e) in [
            ("length", self.length),
            ("angle", self.angle),
            ("time", self.time),
        ] {
            match e {
                0 => {}
                1 => parts.push(name.to_string()),
                e => parts.push(format!("{name}^{e}")),
            }
        }
        f.write_str(&parts.join("·"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suffixes_round_trip_and_convert_to_si() {
        for &(u, s) in Unit::ALL {
            assert_eq!(Unit::parse(s), Some(u));
            assert_eq!(u.as_str(), s);
        }
        assert_eq!(Unit::Mm.to_si(), 1e-3);
        assert_eq!(Unit::In.to_si(), 0.0254);
        assert!((Unit::Deg.to_si() * 180.0 - std::f64::consts::PI).abs() < 1e-15);
        assert!((Unit::MmPerMin.to_si() * 60.0 - 1e-3).abs() < 1e-18);
        assert_eq!(Unit::parse("furlong"), None);
    }

    #[test]
    fn dimensions_of_units() {
        assert_eq!(Unit::Cm.dim(), Dim::LENGTH);
        assert_eq!(Unit::Rad.dim(), Dim::ANGLE);
        assert_eq!(Unit::Ms.dim(), Dim::TIME);
        assert_eq!(Unit::InPerS.dim(), Dim::SPEED);
        assert!(Unit::M.is_length() && !Unit::Deg.is_length());
    }

    #[test]
    fn products_quotients_and_roots() {
        let area = Dim::LENGTH.times(Dim::LENGTH);
        assert_eq!(area, Dim::new(2, 0, 0));
        assert_eq!(area.sqrt(), Some(Dim::LENGTH));
        assert_eq!(Dim::LENGTH.sqrt(), None);
        assert_eq!(Dim::LENGTH.per(Dim::TIME), Dim::SPEED);
        assert_eq!(Dim::SPEED.times(Dim::TIME), Dim::LENGTH);
        assert_eq!(Dim::LENGTH.per(Dim::LENGTH), Dim::NONE);
        assert!(Dim::ANGLE.per(Dim::ANGLE).is_none());
    }

    #[test]
    fn dimensions_have_names_a_maker_reads() {
        assert_eq!(Dim::NONE.to_string(), "number");
        assert_eq!(Dim::LENGTH.to_string(), "length");
        assert_eq!(Dim::SPEED.to_string(), "speed");
        assert_eq!(Dim::new(2, 0, 0).to_string(), "length^2");
        assert_eq!(Dim::new(1, 1, 0).to_string(), "length·angle");
    }
}
