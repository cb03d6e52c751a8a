//! Variable scopes: `let` bindings, loop variables and pattern parameters.
//!
//! A [`Scopes`] is a stack of frames. Blocks push a frame, so a `let` in an inner block
//! shadows an outer one until the block ends. A pattern call starts a new *barrier*:
//! its body sees its parameters, its own lets and the top-level lets of the file the
//! pattern is defined in, never the caller's locals. A binding whose value failed to
//! evaluate holds `None` ("poisoned"): using it is silently an error, because the
//! failure was already reported, so one mistake gives one message.

use super::value::Value;
use crate::span::Span;
use std::collections::HashSet;

/// One name bound to a value.
#[derive(Debug, Clone)]
pub struct Binding {
    /// The name.
    pub name: String,
    /// The value, `None` if its expression failed (already reported).
    pub value: Option<Value>,
    /// Where the name was bound (the key for unused-variable warnings).
    pub span: Span,
}

/// A frame of bindings, newest last.
pub type Frame = Vec<Binding>;

/// What kind of binding a definition is, for warnings.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BindKind {
    /// `let`
    Let,
    /// A pattern parameter.
    Param,
    /// A loop variable (never warned about).
    Loop,
}

/// The stack of local frames plus usage tracking.
#[derive(Debug, Default)]
pub struct Scopes {
    frames: Vec<Frame>,
    barrier: usize,
    used: HashSet<Span>,
    defined: Vec<(Span, String, BindKind)>,
    defined_set: HashSet<Span>,
}

/// The result of a name lookup.
pub enum Lookup<'a> {
    /// Found, with a value.
    Value(&'a Value),
    /// Found, but its value failed to evaluate.
    Poisoned,
    /// Not bound.
    Missing,
}

impl Scopes {
    /// Opens a block frame.
    pub fn push(&mut self) {
        self.frames.push(Vec::new());
    }

    /// Closes the innermost block frame.
    pub fn pop(&mut self) {
        self.frames.pop();
    }

    /// Starts a pattern body: locals below the barrier become invisible. Returns the old
    /// barrier for [`Scopes::leave_call`].
    pub fn enter_call(&mut self) -> usize {
        let old = self.barrier;
        self.barrier = self.frames.len();
        self.frames.push(Vec::new());
        old
    }

    /// Ends a pattern body started with [`Scopes::enter_call`].
    pub fn leave_call(&mut self, old: usize) {
        self.frames.truncate(self.barrier);
        self.barrier = old;
    }

    /// True when no block or pattern frame is open (top level of a file).
    pub fn at_top(&self) -> bool {
        self.frames.is_empty()
    }

    /// Binds `name` in the innermost frame, or in `globals` at the top level.
    pub fn bind(&mut self, globals: &mut Frame, b: Binding, kind: BindKind) {
        if self.defined_set.insert(b.span) {
            self.defined.push((b.span, b.name.clone(), kind));
        }
        match self.frames.last_mut() {
            Some(f) => f.push(b),
            None => globals.push(b),
        }
    }

    /// Looks `name` up in the visible frames, then in `globals`; marks it used.
    pub fn lookup<'a>(&'a mut self, globals: &'a Frame, name: &str) -> Lookup<'a> {
        let found = self.frames[self.barrier..]
            .iter()
            .rev()
            .flat_map(|f| f.iter().rev())
            .chain(globals.iter().rev())
            .find(|b| b.name == name);
        match found {
            Some(b) => {
                self.used.insert(b.span);
                match &b.value {
                    Some(v) => Lookup::Value(v),
                    None => Lookup::Poisoned,
                }
            }
            None => Lookup::Missing,
        }
    }

    /// Every visible name, for "did you mean".
    pub fn visible_names<'a>(&'a self, globals: &'a Frame) -> impl Iterator<Item = &'a str> {
        self.frames[self.barrier..]
            .iter()
            .flat_map(|f| f.iter())
            .chain(globals.iter())
            .map(|b| b.name.as_str())
    }

    /// Definitions never looked up, in definition order, except loop variables and
    /// names starting with `_`.
    pub fn unused(&self) -> impl Iterator<Item = (Span, &str, BindKind)> {
        self.defined
            .iter()
            .filter(|(span, name, kind)| {
                *kind != BindKind::Loop && !name.starts_with('_') && !self.used.contains(span)
            })
            .map(|(s, n, k)| (*s, n.as_str(), *k))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::value::Number;

    fn b(name: &str, v: f64, at: u32) -> Binding {
        Binding {
            name: name.into(),
            value: Some(Value::Number(Number::plain(v))),
            span: Span {
                start: at,
                end: at + 1,
                ..Span::default()
            },
        }
    }

    fn get(s: &mut Scopes, g: &Frame, name: &str) -> Option<f64> {
        match s.lookup(g, name) {
            Lookup::Value(Value::Number(n)) => Some(n.value),
            _ => None,
        }
    }

    #[test]
    fn inner_blocks_shadow_and_calls_hide_locals() {
        let mut s = Scopes::default();
        let mut g = Frame::new();
        s.bind(&mut g, b("x", 1.0, 0), BindKind::Let);
        s.push();
        s.bind(&mut g, b("x", 2.0, 2), BindKind::Let);
        s.bind(&mut g, b("y", 3.0, 4), BindKind::Let);
        s.bind(&mut g, b("z", 4.0, 6), BindKind::Let);
        assert_eq!(get(&mut s, &g, "x"), Some(2.0));
        let old = s.enter_call();
        assert_eq!(get(&mut s, &g, "y"), None);
        assert_eq!(get(&mut s, &g, "x"), Some(1.0));
        s.leave_call(old);
        s.pop();
        assert_eq!(get(&mut s, &g, "x"), Some(1.0));
        let unused: Vec<_> = s.unused().map(|(_, n, _)| n.to_string()).collect();
        assert_eq!(unused, vec!["y".to_string(), "z".to_string()]);
    }
}
