//! The book seed's figures (the embedded `book-data.json`, written by the repository's
//! `book_data` example from the page's own claim views) and the inline figure a
//! `{{#inloop-value KEY}}` directive becomes: the figure, its claim's badge and the
//! tooltip, written into the page at build time so the sentence reads the same with no
//! script. `texts` mirrors `claimTexts` in `web/elements/value.mjs` word for word (the
//! browser test holds the two to the same text on the book seed).

use serde_json::Value;

use crate::error::Error;

/// The widgets' constants a directive's arguments are checked against.
#[derive(Debug, Clone, PartialEq)]
pub struct Constants {
    /// The Clinic's claimed-width range (m).
    pub sigma_hit_range: (f64, f64),
    /// The Clinic's default width (m).
    pub sigma_hit_default: f64,
    /// The Tempering Lab's kappa range.
    pub kappa_range: (f64, f64),
    /// The Tempering Lab's particle counts.
    pub particles_range: (u64, u64),
    /// The trainer's learning-rate range.
    pub lr_range: (f64, f64),
    /// The largest seed.
    pub max_drawn_seed: u64,
}

/// One row of the clinic table on the book seed.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The row's id (`hand_tuned`).
    pub id: String,
    /// Its label.
    pub label: String,
    /// Its claimed width (m).
    pub claimed_sigma_hit: f64,
    /// Held-out NLL.
    pub nll: f64,
    /// ECE.
    pub ece: f64,
    /// PIT chi2.
    pub pit_chi2: f64,
    /// ESS after one update (percent).
    pub ess_percent: f64,
    /// Posterior error (m).
    pub posterior_error: f64,
}

/// One claim of the register on the book seed: the page's claim view.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// Its id.
    pub id: String,
    /// Its chapter line (0: the project's).
    pub line: u64,
    /// Its words.
    pub text: String,
    /// The reading it tests.
    pub reading: String,
    /// The book's figure and relation.
    pub book: String,
    /// Our figure as the register prints it.
    pub ours_text: String,
    /// The one-draw test on the book seed.
    pub pass: bool,
    /// chapter, project or definitional.
    pub kind: String,
    /// The verdict over the distribution seeds.
    pub distribution: Option<Verdict>,
}

/// A claim's verdict over the distribution seeds, as baked.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// holds, fails or unsettled.
    pub verdict: String,
    /// The count it rests on.
    pub holds: u64,
    /// Seeds run.
    pub seeds: u64,
    /// Our 95% interval's ends as the register prints them, for a flat figure.
    pub interval: Option<(String, String)>,
}

/// Everything the preprocessor knows of the book seed.
#[derive(Debug, Clone, PartialEq)]
pub struct BookData {
    /// The book seed.
    pub seed: u64,
    /// The widgets' constants.
    pub constants: Constants,
    /// The clinic table.
    pub table: Vec<Row>,
    /// The claims register.
    pub claims: Vec<Claim>,
}

fn get<'a>(v: &'a Value, key: &str, at: &str) -> Result<&'a Value, Error> {
    v.get(key)
        .ok_or_else(|| Error::new(format!("book data: {at} has no '{key}'")))
}
fn f(v: &Value, key: &str, at: &str) -> Result<f64, Error> {
    get(v, key, at)?
        .as_f64()
        .ok_or_else(|| Error::new(format!("book data: {at}.{key} is not a number")))
}
fn s(v: &Value, key: &str, at: &str) -> Result<String, Error> {
    Ok(get(v, key, at)?
        .as_str()
        .ok_or_else(|| Error::new(format!("book data: {at}.{key} is not a string")))?
        .to_string())
}
fn pair(v: &Value, key: &str, at: &str) -> Result<(f64, f64), Error> {
    let a = get(v, key, at)?;
    match (
        a.get(0).and_then(Value::as_f64),
        a.get(1).and_then(Value::as_f64),
    ) {
        (Some(x), Some(y)) => Ok((x, y)),
        _ => Err(Error::new(format!(
            "book data: {at}.{key} is not a pair of numbers"
        ))),
    }
}

impl BookData {
    /// The data embedded at build time.
    pub fn embedded() -> Result<BookData, Error> {
        let bytes = crate::assets::asset("book-data.json")
            .map(|a| a.bytes)
            .unwrap_or_default();
        let text = std::str::from_utf8(bytes).map_err(|e| Error::new(format!("book data: {e}")))?;
        BookData::parse(text)
    }

    /// Reads `inloop-book-data-v1`.
    pub fn parse(text: &str) -> Result<BookData, Error> {
        let v: Value =
            serde_json::from_str(text).map_err(|e| Error::new(format!("book data: {e}")))?;
        if v.get("schema").and_then(Value::as_str) != Some("inloop-book-data-v1") {
            return Err(Error::new("book data: not an inloop-book-data-v1 document"));
        }
        let c = get(&v, "constants", "the document")?;
        let clinic = get(c, "clinic", "constants")?;
        let tempering = get(c, "tempering", "constants")?;
        let trainer = get(c, "trainer", "constants")?;
        let particles = pair(tempering, "particles_range", "constants.tempering")?;
        let constants = Constants {
            sigma_hit_range: pair(clinic, "sigma_hit_range", "constants.clinic")?,
            sigma_hit_default: f(clinic, "sigma_hit_default", "constants.clinic")?,
            kappa_range: pair(tempering, "kappa_range", "constants.tempering")?,
            particles_range: (particles.0 as u64, particles.1 as u64),
            lr_range: pair(trainer, "lr_range", "constants.trainer")?,
            max_drawn_seed: f(c, "max_drawn_seed", "constants")? as u64,
        };
        let mut table = Vec::new();
        for r in get(&v, "table", "the document")?
            .as_array()
            .into_iter()
            .flatten()
        {
            table.push(Row {
                id: s(r, "id", "a row")?,
                label: s(r, "label", "a row")?,
                claimed_sigma_hit: f(r, "claimed_sigma_hit", "a row")?,
                nll: f(r, "nll", "a row")?,
                ece: f(r, "ece", "a row")?,
                pit_chi2: f(r, "pit_chi2", "a row")?,
                ess_percent: f(r, "ess_percent", "a row")?,
                posterior_error: f(r, "posterior_error", "a row")?,
            });
        }
        let mut claims = Vec::new();
        for c in get(&v, "claims", "the document")?
            .as_array()
            .into_iter()
            .flatten()
        {
            let id = s(c, "id", "a claim")?;
            let at = format!("claim {id}");
            let distribution = match c.get("distribution") {
                Some(d) if !d.is_null() => {
                    let interval = match d.get("interval_text") {
                        Some(i) if !i.is_null() => match (
                            i.get(0).and_then(Value::as_str),
                            i.get(1).and_then(Value::as_str),
                        ) {
                            (Some(a), Some(b)) => Some((a.to_string(), b.to_string())),
                            _ => {
                                return Err(Error::new(format!(
                                    "book data: {at}: interval_text is not two strings"
                                )))
                            }
                        },
                        _ => None,
                    };
                    Some(Verdict {
                        verdict: s(d, "verdict", &at)?,
                        holds: f(d, "holds", &at)? as u64,
                        seeds: f(d, "seeds", &at)? as u64,
                        interval,
                    })
                }
                _ => None,
            };
            claims.push(Claim {
                line: f(c, "line", &at)? as u64,
                text: s(c, "text", &at)?,
                reading: s(c, "reading", &at)?,
                book: s(c, "book", &at)?,
                ours_text: s(c, "ours_text", &at)?,
                pass: get(c, "pass", &at)?
                    .as_bool()
                    .ok_or_else(|| Error::new(format!("book data: {at}.pass is not a boolean")))?,
                kind: s(c, "kind", &at)?,
                distribution,
                id,
            });
        }
        Ok(BookData {
            seed: f(&v, "seed", "the document")? as u64,
            constants,
            table,
            claims,
        })
    }

    /// The claim an inline figure's key names: a claim's id (`hand_ece`) or a table cell
    /// as `row.column` (`hand_tuned.ece`, the claim `cell_hand_tuned_ece`).
    pub fn claim(&self, key: &str) -> Result<&Claim, Error> {
        let id = match key.split_once('.') {
            Some((row, column)) => format!("cell_{row}_{column}"),
            None => key.to_string(),
        };
        if let Some(c) = self.claims.iter().find(|c| c.id == id) {
            return Ok(c);
        }
        let cells: Vec<String> = self
            .claims
            .iter()
            .filter_map(|c| c.id.strip_prefix("cell_"))
            .map(|cell| self.cell_key(cell))
            .collect();
        let mut near: Vec<&str> = self
            .claims
            .iter()
            .map(|c| c.id.as_str())
            .filter(|c| !c.starts_with("cell_") && (c.contains(key) || key.contains(*c)))
            .collect();
        near.truncate(6);
        Err(Error::new(format!(
            "'{key}' names no claim of the register{}; a table cell is row.column ({}, ...; rows {}), any other claim its id (hand_ece, em_sigma_hit, cal_ess_gain, ...: the README's register lists all {})",
            if near.is_empty() { String::new() } else { format!(" (did you mean {}?)", near.join(", ")) },
            cells.iter().take(3).cloned().collect::<Vec<_>>().join(", "),
            self.table.iter().map(|r| r.id.as_str()).collect::<Vec<_>>().join(", "),
            self.claims.len()
        )))
    }

    /// `hand_tuned_ece` as `hand_tuned.ece`: the row is the longest table id it starts with.
    fn cell_key(&self, cell: &str) -> String {
        let row = self
            .table
            .iter()
            .map(|r| r.id.as_str())
            .filter(|id| cell.starts_with(&format!("{id}_")))
            .max_by_key(|id| id.len());
        match row {
            Some(r) => format!("{r}.{}", &cell[r.len() + 1..]),
            None => cell.to_string(),
        }
    }
}

/// The visible and spoken parts of an inline figure (`claimTexts` in `web/elements/value.mjs`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Texts {
    /// The figure.
    pub figure: String,
    /// The badge's words: the verdict and its count.
    pub badge: String,
    /// The one-draw mark.
    pub mark: &'static str,
    /// What a screen reader hears after the badge.
    pub spoken: String,
    /// The tooltip.
    pub tip: String,
    /// holds, fails, unsettled or "".
    pub verdict: String,
    /// pass or fail.
    pub draw: &'static str,
}

/// The texts of `claim` on `seed`.
pub fn texts(claim: &Claim, seed: u64) -> Texts {
    let draw = if claim.pass { "passes" } else { "fails" };
    let (badge, over, verdict) = match &claim.distribution {
        None => (
            format!("{draw} on seed {seed}"),
            "No verdict over the distribution seeds".to_string(),
            String::new(),
        ),
        Some(Verdict {
            verdict: v,
            holds,
            seeds,
            interval,
        }) => {
            let over = match interval {
                Some((lo, hi)) => {
                    let place = if v == "holds" { "inside" } else { "outside" };
                    format!("Over seeds 1-{seeds}: {v}, the book's figure {place} our 95% interval [{lo}, {hi}] ({holds}/{seeds} seeds as far out)")
                }
                None => format!("Over seeds 1-{seeds}: {v} on {holds}/{seeds} seeds"),
            };
            (format!("{v} {holds}/{seeds}"), over, v.clone())
        }
    };
    let counted = if claim.kind == "definitional" {
        " (definitional: not counted)"
    } else {
        ""
    };
    let reading = if claim.reading.is_empty() {
        String::new()
    } else {
        format!(" (reading: {})", claim.reading)
    };
    let line = if claim.line == 0 {
        String::new()
    } else {
        format!(", line {}", claim.line)
    };
    Texts {
        figure: claim.ours_text.clone(),
        badge,
        mark: if claim.pass { "✓" } else { "✗" },
        spoken: format!(" (seed {seed}: {draw} this draw)"),
        tip: format!(
            "The book: {}. {}{reading}{line}. {over}{counted}. Seed {seed}: {}, {draw} this draw.",
            claim.book, claim.text, claim.ours_text
        ),
        verdict,
        draw: if claim.pass { "pass" } else { "fail" },
    }
}

/// Text made safe inside HTML and inside Markdown's inline parsing: the characters either
/// would read as markup become character references.
pub fn escape_html(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' | '*' | '_' | '[' | ']' | '\\' | '`' | '~' | '|' | '$' => {
                out.push_str(&format!("&#{};", ch as u32))
            }
            _ => out.push(ch),
        }
    }
    out
}

/// The inline element for `claim` on the book seed; `tip_id` must be unique in the book
/// (mdBook's print page holds every chapter).
pub fn inline_html(claim: &Claim, seed: u64, tip_id: &str) -> String {
    let t = texts(claim, seed);
    format!(
        "<inloop-value claim=\"{id}\" seed=\"{seed}\" data-verdict=\"{verdict}\" data-draw=\"{draw}\"><span class=\"inloop-value-figure\">{figure}</span> <span class=\"inloop-value-badge\" tabindex=\"0\" aria-describedby=\"{tip_id}\">{badge} <span class=\"inloop-value-mark\" aria-hidden=\"true\">{mark}</span><span class=\"inloop-sr\">{spoken}</span></span><span class=\"inloop-value-tip\" role=\"tooltip\" id=\"{tip_id}\">{tip}</span></inloop-value>",
        id = escape_html(&claim.id),
        verdict = t.verdict,
        draw = t.draw,
        figure = escape_html(&t.figure),
        badge = escape_html(&t.badge),
        mark = t.mark,
        spoken = escape_html(&t.spoken),
        tip = escape_html(&t.tip),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_data_reads_and_names_its_claims() {
        let d = BookData::embedded().unwrap();
        assert_eq!(d.seed, 25);
        assert!(d.claims.len() > 50 && d.table.len() == 8);
        let cell = d.claim("hand_tuned.ece").unwrap();
        assert_eq!(cell.id, "cell_hand_tuned_ece");
        assert_eq!(d.claim("cell_hand_tuned_ece").unwrap(), cell);
        assert_eq!(d.cell_key("best_nll_width_ece"), "best_nll_width.ece");
        let e = d.claim("hand_tuned.pit_chi2").unwrap_err().to_string();
        assert!(
            e.contains("'hand_tuned.pit_chi2' names no claim") && e.contains("rows hand_tuned, em"),
            "{e}"
        );
        assert!(d
            .claim("hand_ec")
            .unwrap_err()
            .to_string()
            .contains("did you mean hand_ece"));
    }

    #[test]
    fn texts_follow_the_register() {
        let claim = Claim {
            id: "cell_hand_tuned_ece".into(),
            line: 751,
            text: "table cell".into(),
            reading: String::new(),
            book: "0.1074".into(),
            ours_text: "0.1036".into(),
            pass: false,
            kind: "chapter".into(),
            distribution: Some(Verdict {
                verdict: "holds".into(),
                holds: 50,
                seeds: 100,
                interval: Some(("0.0953".into(), "0.1149".into())),
            }),
        };
        let t = texts(&claim, 25);
        assert_eq!(t.badge, "holds 50/100");
        assert_eq!(t.mark, "✗");
        assert_eq!(t.spoken, " (seed 25: fails this draw)");
        assert_eq!(
            t.tip,
            "The book: 0.1074. table cell, line 751. Over seeds 1-100: holds, the book's figure inside our 95% interval [0.0953, 0.1149] (50/100 seeds as far out). Seed 25: 0.1036, fails this draw."
        );
        let html = inline_html(&claim, 25, "tip-1");
        assert!(
            html.starts_with("<inloop-value claim=\"cell&#95;hand&#95;tuned&#95;ece\""),
            "{html}"
        );
        assert!(!html.contains('\n'));
    }

    #[test]
    fn escaping_leaves_no_markup() {
        assert_eq!(
            escape_html("a < b & *c* [d] `e` _f_"),
            "a &lt; b &amp; &#42;c&#42; &#91;d&#93; &#96;e&#96; &#95;f&#95;"
        );
    }
}
