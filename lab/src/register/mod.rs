//! The claims register beyond one clinic run: the chapter's claims about its instruments
//! and filters (`engine`), the exercises' measurements and claims (`exercises`, with
//! Exercise 7's hallway filter in `hallway`), and the sentences that cannot be tested here
//! with the reason. With the clinic's claims (`clinic::claims`) it covers every
//! quantitative or ordinal sentence of the chapter, each with its line.

pub mod engine;
pub mod exercises;
pub mod hallway;
pub mod sentences;

use alloc::string::String;
use alloc::vec::Vec;

use crate::clinic::{
    cell_text, claims, line_text, markdown_claims, markdown_table, Book, Claim, ClaimKind,
    ClaimSpec, Distributions,
};
use inloop_core::error::Result;
use inloop_files::JsonWriter;

/// A claim's description for the register's builders.
pub(crate) fn spec(id: &'static str, line: u32, text: &'static str, book: Book) -> ClaimSpec {
    ClaimSpec::new(id, line, text, book)
}

/// A sentence of the chapter that states a number or an ordering the engine cannot check,
/// with the reason.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Untested {
    /// Its line.
    pub line: u32,
    /// What it says, in our words.
    pub text: &'static str,
    /// Why it is not checked.
    pub why: &'static str,
}

/// The chapter's sentences the register does not test.
pub const UNTESTED: [Untested; 8] = [
    Untested {
        line: 23,
        text: "the robot loses itself inside twenty seconds, committing to a pose 30 cm wrong",
        why: "the chapter gives no run to repeat: not the robot's speed, scan rate, filter or map",
    },
    Untested {
        line: 53,
        text: "resampling clones that single particle four hundred times",
        why: "an illustration of M = 400 particles, not a measurement of any setup",
    },
    Untested {
        line: 55,
        text:
            "K correlated beams counted as independent multiply every log-odds by about K / K_eff",
        why: "Chapter 10's result; this chapter only cites it",
    },
    Untested {
        line: 200,
        text: "with one parameter a temperature cannot overfit a validation set of any reasonable size",
        why: "it names no size or gap to measure; the clinic's fits on 800 validation beams are judged on held-out beams in the table",
    },
    Untested {
        line: 271,
        text: "with two parameters forward mode is cheaper than backpropagation through time and gives bit-identical gradients",
        why: "the engine implements forward mode only (DiffKf1d, checked against central differences); there is no reverse mode to time or compare bits with",
    },
    Untested {
        line: 567,
        text: "DiffKf1d is about forty lines with no dependencies",
        why: "a property of the chapter's listing, not of a computation",
    },
    Untested {
        line: 742,
        text: "the TypeScript port's eleven invariants all pass",
        why: "the chapter's own port, not this engine",
    },
    Untested {
        line: 371,
        text:
            "a diffusion policy keeps both ways around an obstacle where a regressed mean hits it",
        why: "the chapter gives it no widget or setup, and the engine has no policy",
    },
];

/// The register's claims that do not depend on a clinic seed.
#[derive(Debug, Clone, PartialEq)]
pub struct Register {
    /// The instruments' and filters' claims.
    pub engine: Vec<Claim>,
    /// The exercises' claims.
    pub exercises: Vec<Claim>,
}

/// Measures every claim of the register that does not depend on a clinic seed.
pub fn register() -> Result<Register> {
    Ok(Register {
        engine: {
            let mut engine = engine::engine_claims();
            engine.extend(sentences::sentence_claims());
            engine
        },
        exercises: exercises::exercise_claims()?,
    })
}

/// One register table as Markdown: line, claim and reading, book, ours, verdict, and the
/// same test on the chapter's own numbers.
pub fn markdown_register(claims: &[Claim]) -> String {
    use core::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| line | claim | book | ours | verdict | book against itself |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    for c in claims {
        let reading = if c.reading.is_empty() {
            String::new()
        } else {
            alloc::format!(" (reading: {})", c.reading)
        };
        let itself = match (c.book_itself, c.book_itself_holds()) {
            (Some(v), Some(true)) => alloc::format!("{} pass", number(v)),
            (Some(v), Some(false)) => alloc::format!("{} **fail**", number(v)),
            _ => String::from("-"),
        };
        let verdict = match (c.kind, c.pass) {
            (ClaimKind::Definitional, true) => "definitional (not counted): pass",
            (ClaimKind::Definitional, false) => "definitional (not counted): **fail**",
            (_, true) => "holds",
            (_, false) => "**fails**",
        };
        let _ = writeln!(
            s,
            "| {} | `{}` {} | {} | {} | {} | {} |",
            line_text(c.line),
            c.id,
            cell_text(&alloc::format!("{}{}", c.text, reading)),
            cell_text(&c.book.text()),
            number(c.ours),
            verdict,
            itself
        );
    }
    s
}

/// The untested sentences as Markdown.
pub fn markdown_untested() -> String {
    use core::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| line | the chapter says | why the register does not test it |"
    );
    let _ = writeln!(s, "|---|---|---|");
    for u in UNTESTED {
        let _ = writeln!(
            s,
            "| {} | {} | {} |",
            u.line,
            cell_text(u.text),
            cell_text(u.why)
        );
    }
    s
}

pub use crate::format::number;

/// The register as JSON (schema `inloop-register-v1`).
pub fn register_json(r: &Register) -> String {
    let mut w = JsonWriter::new();
    w.begin_object()
        .field_string("schema", "inloop-register-v1");
    for (key, claims) in [("engine", &r.engine), ("exercises", &r.exercises)] {
        w.key(key).begin_array();
        for c in claims.iter() {
            w.begin_object()
                .field_string("id", c.id)
                .field_integer("line", c.line as u64)
                .field_string("kind", c.kind.id())
                .field_string("text", c.text)
                .field_string("reading", c.reading)
                .field_string("book", &c.book.text())
                .field_number("ours", c.ours)
                .field_bool("pass", c.pass)
                .end_object();
        }
        w.end_array();
    }
    w.key("untested").begin_array();
    for u in UNTESTED {
        w.begin_object()
            .field_integer("line", u.line as u64)
            .field_string("text", u.text)
            .field_string("why", u.why)
            .end_object();
    }
    w.end_array();
    w.end_object();
    w.finish()
}

/// The README's clinic block: for the chapter's sensor and for the range-dependent
/// LiDAR, the table and the clinic's claims on the book seed with their verdicts over the
/// distribution seeds (`d`); then the rest of the register (the engine's claims, the
/// exercises' and the untested sentences). `crate::readme` puts it between its markers.
pub fn clinic_block_body(d: &Distributions) -> String {
    let mut s = String::new();
    for (title, sd) in [
        ("The chapter's sensor (book numbers in parentheses)", &d.book),
        ("The range-dependent LiDAR (`RangeDependentSensor::lidar()`; the chapter prints no numbers for it)", &d.range_dependent),
    ] {
        s.push_str("\n\n**");
        s.push_str(title);
        s.push_str("**\n\n");
        s.push_str(&alloc::format!(
            "Each cell: ours on seed {}, ± the standard deviation over seeds 1-{}, [the 95% bootstrap interval over the seed's {} held-out beams], (the chapter's figure).\n\n",
            sd.config.seed,
            sd.over.seeds,
            sd.run.row(crate::clinic::ClinicRow::HandTuned).eval.report.n
        ));
        s.push_str(&markdown_table(&sd.run, &sd.over, &sd.intervals));
        s.push('\n');
        s.push_str(&markdown_claims(
            sd.config.seed,
            &claims(&sd.run),
            &sd.over.claims,
        ));
    }
    match register() {
        Ok(register) => {
            for (title, claims) in [
                (
                    "The instruments and the filters (fixed seeds; no clinic run; deterministic, so a plain verdict)",
                    &register.engine,
                ),
                (
                    "The exercises (`cargo run --release --example exercises` prints their measurements)",
                    &register.exercises,
                ),
            ] {
                s.push_str("\n\n**");
                s.push_str(title);
                s.push_str("**\n\n");
                s.push_str(&markdown_register(claims));
            }
        }
        Err(e) => s.push_str(&alloc::format!("\n\nthe register failed: {e}\n")),
    }
    s.push_str("\n\n**Sentences the register does not test**\n\n");
    s.push_str(&markdown_untested());
    s
}
