//! Front-end speed: lexing, parsing, evaluating and formatting (`carvec fmt`) a
//! generated 5,000-line carve program.
//!
//! Run with `cargo bench --bench frontend`; the figures go in `docs/performance.md`.
//! The program mixes every kind of statement a real file has (header, lets,
//! patterns with loops and ifs, transforms, all cut forms with overrides).

use carvec::span::FileId;
use carvec::syntax::{layout, parse};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::fmt::Write;
use std::hint::black_box;

/// A program of about `lines` lines; deterministic.
pub fn program(lines: usize) -> String {
    let mut s = String::from(
        "units mm\nskills default\nworkpiece surface_z=-18.2 origin=(480, -90) heading=0deg size=(300, 80)\n\
         travel safe_z=12 speed=60mm/s clearance=4\nset tool_tilt=4deg, plane_offset=-5\n",
    );
    let mut i = 0;
    while s.lines().count() < lines {
        let _ = write!(
            s,
            "/// Groove number {i}.\n\
             pattern groove{i}(n, pitch=2mm, depth=-5) {{\n\
             \x20 for k in 0..n step 1 {{\n\
             \x20   let x = k * pitch + {i}mm\n\
             \x20   if k % 2 == 0 && x < 100mm {{\n\
             \x20     cut line from (x, 0) to (x + 10mm, 5mm) with plane_offset=depth, skill=straight_short\n\
             \x20   }} else {{\n\
             \x20     cut arc center (x, 0) radius 4 from 0deg to 90deg + k * 1deg ccw\n\
             \x20   }}\n\
             \x20 }}\n\
             }}\n\
             rotate {i}deg about (10, 10) {{\n\
             \x20 groove{i}(n=4, pitch=1.5mm)\n\
             \x20 cut arc from (0, 0) to (10, 0) radius 6 cw with speed=20mm/s\n\
             \x20 cut polyline [(0, 0), (10, 5),\n\
             \x20   (20, sin(30deg) * 3), (30, -max(1, 2))]\n\
             }}\n\
             let total{i} = hypot(3mm, 4mm) / 2 + (1, 2).x * 1mm\n"
        );
        i += 1;
    }
    s
}

fn bench(c: &mut Criterion) {
    let text = program(5000);
    let mut group = c.benchmark_group("frontend");
    group.throughput(Throughput::Bytes(text.len() as u64));
    group.bench_function("logos_5000_lines", |b| {
        b.iter(|| carvec::syntax::lexer::raw_tokens(black_box(&text)).len())
    });
    group.bench_function("lex_5000_lines", |b| {
        b.iter(|| layout::tokenize(FileId(0), black_box(&text)).tokens.len())
    });
    group.bench_function("lex_parse_5000_lines", |b| {
        b.iter(|| {
            let p = parse(FileId(0), black_box(&text));
            assert!(p.diagnostics.is_empty());
            p.program.items.len()
        })
    });
    group.bench_function("lex_parse_eval_5000_lines", |b| {
        b.iter(|| {
            let ev = carvec::eval::evaluate_source("bench.carve", black_box(&text), None);
            assert!(!ev.has_errors(), "{:?}", ev.diagnostics.first());
            ev.drawing.map_or(0, |d| d.cuts.len())
        })
    });
    group.bench_function("format_5000_lines", |b| {
        b.iter(|| {
            let out = carvec::syntax::format::format(black_box(&text)).expect("parses");
            out.len()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
