//! Tests of the visitor: what it reaches, in which order, and where overrides stop it.

use super::*;
use crate::span::FileId;

/// Every statement kind but `Error` and every expression kind but `Error`, each at
/// least once, with expressions in every slot a statement has.
const ALL: &str = r#"units mm
skills default
workpiece surface_z=-1 size=(10, 20)
use petal from "std/flower"
let a = -(1 + 2) * 3mm
let s = "text"
pattern p(x, y = !true) {
  cut line from (x, 0) to (a.x, 1) with depth=2mm
}
for i in 0..3 step 1 {
  p(i, y = false)
}
if a > 0 {
  translate (1, 2) {
    cut arc center (0, 0) radius 1 from 0deg to 90deg cw
  }
} else {
  rotate 10deg about (0, 0) {
    cut polyline [(0, 0), (1, 1)]
  }
}
{
  mirror 0deg {
    scale 2 about (sqrt(4), 0) {
      cut arc from (0, 0) to (1, 1) radius 2 ccw
    }
  }
}
"#;

fn parse(text: &str) -> Program {
    let parsed = crate::syntax::parse(FileId(0), text);
    assert!(parsed.diagnostics.is_empty(), "{:?}", parsed.diagnostics);
    parsed.program
}

/// Records the source text of every expression and the kind of every statement.
#[derive(Default)]
struct Record<'t> {
    text: &'t str,
    exprs: Vec<&'t str>,
    stmts: Vec<&'static str>,
    args: Vec<String>,
    /// Whether to descend into operands, and into blocks.
    shallow_exprs: bool,
    shallow_blocks: bool,
}

fn kind(s: &StmtKind) -> &'static str {
    match s {
        StmtKind::Units(_) => "units",
        StmtKind::Skills(_) => "skills",
        StmtKind::Settings { .. } => "settings",
        StmtKind::Use { .. } => "use",
        StmtKind::Let { .. } => "let",
        StmtKind::For { .. } | StmtKind::ForEach { .. } => "for",
        StmtKind::If { .. } => "if",
        StmtKind::Pattern { .. } => "pattern",
        StmtKind::Call { .. } => "call",
        StmtKind::Transform { .. } => "transform",
        StmtKind::Cut { .. } => "cut",
        StmtKind::Block(_) => "block",
        StmtKind::Error => "error",
    }
}

impl<'ast> Visit<'ast> for Record<'_> {
    fn visit_stmt(&mut self, s: &'ast Stmt) {
        self.stmts.push(kind(&s.node));
        walk_stmt(self, s);
    }

    fn visit_block(&mut self, b: &'ast Block) {
        if !self.shallow_blocks {
            walk_block(self, b);
        }
    }

    fn visit_expr(&mut self, e: &'ast Expr) {
        self.exprs.push(&self.text[e.span.range()]);
        if !self.shallow_exprs {
            walk_expr(self, e);
        }
    }

    fn visit_named_arg(&mut self, a: &'ast NamedArg, site: ArgSite<'ast>) {
        let site = match site {
            ArgSite::Setting(s) => format!("{s:?}"),
            ArgSite::Override => "override".into(),
            ArgSite::Call(p) => format!("call {}", p.node),
        };
        self.args.push(format!("{} in {site}", a.name.node));
        walk_named_arg(self, a);
    }
}

fn record(text: &str, shallow_exprs: bool, shallow_blocks: bool) -> Record<'_> {
    let program = parse(text);
    let mut r = Record {
        text,
        shallow_exprs,
        shallow_blocks,
        ..Record::default()
    };
    r.visit_program(&program);
    r
}

#[test]
fn reaches_every_expression_in_source_order() {
    let r = record(ALL, false, false);
    // Line by line: workpiece; let a, let s; the pattern's default, its cut's geometry
    // and override; for and its call; if, translate, arc; rotate, polyline; mirror,
    // scale, arc through points.
    let expected = "-1 | 1 | (10, 20) | 10 | 20 | \
        -(1 + 2) * 3mm | -(1 + 2) | (1 + 2) | 1 | 2 | 3mm | \"text\" | \
        !true | true | (x, 0) | x | 0 | (a.x, 1) | a.x | a | 1 | 2mm | \
        0 | 3 | 1 | i | false | \
        a > 0 | a | 0 | (1, 2) | 1 | 2 | (0, 0) | 0 | 0 | 1 | 0deg | 90deg | \
        10deg | (0, 0) | 0 | 0 | [(0, 0), (1, 1)] | (0, 0) | 0 | 0 | (1, 1) | 1 | 1 | \
        0deg | 2 | (sqrt(4), 0) | sqrt(4) | 4 | 0 | (0, 0) | 0 | 0 | (1, 1) | 1 | 1 | 2";
    assert_eq!(r.exprs.join(" | "), expected);
}

#[test]
fn reaches_every_statement_and_named_argument() {
    let r = record(ALL, false, false);
    let expected = "units skills settings use let let pattern cut for call \
        if transform cut transform cut block transform transform cut";
    assert_eq!(r.stmts.join(" "), expected);
    let args = "surface_z in Workpiece, size in Workpiece, depth in override, y in call p";
    assert_eq!(r.args.join(", "), args);
}

#[test]
fn a_visitor_that_stops_does_not_see_children() {
    let r = record(ALL, true, false);
    assert!(r.exprs.contains(&"-(1 + 2) * 3mm"));
    assert!(!r.exprs.contains(&"(1 + 2)"), "operands were visited");
    assert!(
        !r.exprs.contains(&"sqrt(4)"),
        "a tuple's items were visited"
    );
    assert_eq!(r.exprs.len(), 28);

    let r = record(ALL, false, true);
    let tops = "units skills settings use let let pattern for if block";
    assert_eq!(r.stmts.join(" "), tops);
    // The pattern's default and the for's range and the if's condition are heads.
    assert!(r.exprs.contains(&"!true"));
    assert!(r.exprs.contains(&"a > 0"));
    assert!(!r.exprs.contains(&"(x, 0)"), "a block was entered");
}

#[test]
fn head_and_blocks_split_a_statement() {
    let text = "if true { let x = 1 } else { let y = 2 }\n";
    let mut program = parse(text);
    let mut r = Record {
        text,
        ..Record::default()
    };
    walk_stmt_head(&mut r, &program.items[0]);
    assert_eq!(r.exprs, ["true"]);
    assert!(r.stmts.is_empty());
    walk_stmt_blocks(&mut r, &program.items[0]);
    assert_eq!(r.exprs, ["true", "1", "2"]);
    assert_eq!(r.stmts, ["let", "let"]);
    let spans: Vec<&str> = blocks_mut(&mut program.items[0].node)
        .into_iter()
        .map(|b| &text[b.span.range()])
        .collect();
    assert_eq!(spans, ["{ let x = 1 }", "{ let y = 2 }"]);
    let mut leaf = StmtKind::Error;
    assert!(blocks_mut(&mut leaf).is_empty());
}
