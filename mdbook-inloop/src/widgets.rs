//! The three widgets a `{{#inloop KIND ...}}` directive makes: each kind's attributes,
//! checked by name and value before anything is written (the ranges are the widgets' own
//! constants, from the embedded book data), and the element's HTML with its fallback.

use crate::config::HashMode;
use crate::directive::Arg;
use crate::error::Error;
use crate::figures::{escape_html, BookData};

/// A widget kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// `<inloop-clinic>`: the Calibration Clinic.
    Clinic,
    /// `<inloop-tempering>`: the Tempering Lab.
    Tempering,
    /// `<inloop-trainer>`: the Differentiable Filter Trainer.
    Trainer,
}

/// The kinds' names in a directive, in the order an error lists them.
pub const KINDS: &[&str] = &["clinic", "tempering", "trainer"];

/// Attributes every widget takes (`elements/base.mjs`' `baseAttributes`).
pub const BASE_ATTRIBUTES: &[&str] = &["panels", "theme", "ns", "hash", "paused"];

impl Kind {
    /// The kind named `s` in a directive.
    pub fn parse(s: &str) -> Option<Kind> {
        match s {
            "clinic" => Some(Kind::Clinic),
            "tempering" => Some(Kind::Tempering),
            "trainer" => Some(Kind::Trainer),
            _ => None,
        }
    }

    /// The custom element's tag.
    pub fn tag(self) -> &'static str {
        match self {
            Kind::Clinic => "inloop-clinic",
            Kind::Tempering => "inloop-tempering",
            Kind::Trainer => "inloop-trainer",
        }
    }

    /// The element's own attributes (its class's `static attributes`).
    pub fn attributes(self) -> &'static [&'static str] {
        match self {
            Kind::Clinic => &["sigma-hit", "seed", "row"],
            Kind::Tempering => &["kappa", "seed", "particles", "steps-per-frame"],
            Kind::Trainer => &["lr", "cheat", "seed", "steps", "epochs", "epochs-per-frame"],
        }
    }

    /// The panels `panels` may name (its class's `static panelNames`).
    pub fn panels(self) -> &'static [&'static str] {
        match self {
            Kind::Clinic => &[
                "controls",
                "rows",
                "weights",
                "export",
                "tiles",
                "ess",
                "reliability",
                "pit",
                "before",
                "after",
                "optima",
                "table",
                "claims",
                "grade",
            ],
            Kind::Tempering => &["transport", "controls", "export", "tiles", "map", "ess"],
            Kind::Trainer => &[
                "transport",
                "cheat",
                "controls",
                "export",
                "tiles",
                "series",
                "loss",
                "params",
            ],
        }
    }
}

/// A widget as a directive asked for it, its attributes checked.
#[derive(Debug, Clone, PartialEq)]
pub struct Widget {
    /// Which widget.
    pub kind: Kind,
    /// Its attributes in the directive's order, `hash` included, as written on the element
    /// (a flag's value is None).
    pub attrs: Vec<(String, Option<String>)>,
}

impl Widget {
    /// Whether it is a Clinic that shows its grade panel (and so needs the grade's module).
    pub fn grades(&self) -> bool {
        self.kind == Kind::Clinic
            && self
                .attrs
                .iter()
                .find(|(k, _)| k == "panels")
                .and_then(|(_, v)| v.as_deref())
                .is_none_or(|v| v.split(',').any(|p| p.trim() == "grade"))
    }
}

fn number(v: &str) -> Option<f64> {
    v.trim().parse::<f64>().ok().filter(|x| x.is_finite())
}

fn whole(v: &str) -> Option<u64> {
    v.trim().parse::<u64>().ok()
}

/// Checks a directive's arguments for `kind` and returns the widget; `hash` is the book's
/// mode unless the directive sets one. Every error names the argument.
pub fn widget(kind: Kind, args: &[Arg], hash: HashMode, data: &BookData) -> Result<Widget, Error> {
    let c = &data.constants;
    let mut attrs: Vec<(String, Option<String>)> = Vec::new();
    let known = || {
        let mut all: Vec<&str> = kind.attributes().to_vec();
        all.extend_from_slice(BASE_ATTRIBUTES);
        all.join(", ")
    };
    for arg in args {
        let name = arg.name.as_str();
        if attrs.iter().any(|(k, _)| k == name) {
            return Err(Error::new(format!("'{name}' is given twice")));
        }
        if !kind.attributes().contains(&name) && !BASE_ATTRIBUTES.contains(&name) {
            return Err(Error::new(format!(
                "the {} has no attribute '{name}'; its attributes are {}",
                KINDS[kind as usize],
                known()
            )));
        }
        let value = arg.value.as_deref();
        let need = |what: &str| Error::new(format!("'{name}' needs a value: {name}={what}"));
        let bad = |v: &str, what: &str| Error::new(format!("{name}={v}: {what}"));
        let in_range = |v: &str, (lo, hi): (f64, f64), unit: &str| -> Result<(), Error> {
            match number(v) {
                Some(x) if (lo..=hi).contains(&x) => Ok(()),
                _ => Err(bad(v, &format!("must be a number from {lo} to {hi}{unit}"))),
            }
        };
        let count = |v: &str, lo: u64, hi: u64| -> Result<(), Error> {
            match whole(v) {
                Some(n) if (lo..=hi).contains(&n) => Ok(()),
                _ => Err(bad(v, &format!("must be a whole number from {lo} to {hi}"))),
            }
        };
        let flag = matches!(name, "paused" | "cheat");
        if flag {
            match value {
                None | Some("true") => attrs.push((
                    name.to_string(),
                    if name == "cheat" {
                        Some("true".into())
                    } else {
                        None
                    },
                )),
                Some("false") => {}
                Some(v) => return Err(bad(v, "a flag is written alone, or =true / =false")),
            }
            continue;
        }
        let v = value.ok_or_else(|| need("..."))?;
        match name {
            "sigma-hit" => in_range(v, c.sigma_hit_range, " (metres)")?,
            "kappa" => in_range(v, c.kappa_range, "")?,
            "lr" => in_range(v, c.lr_range, "")?,
            "seed" => count(v, 0, c.max_drawn_seed)?,
            "particles" => count(v, c.particles_range.0, c.particles_range.1)?,
            "steps-per-frame" => count(v, 1, 1000)?,
            "epochs-per-frame" => count(v, 1, 20000)?,
            "steps" | "epochs" => count(v, 1, u32::MAX as u64)?,
            "row" => {
                if !data.table.iter().any(|r| r.id == v) {
                    let ids: Vec<&str> = data.table.iter().map(|r| r.id.as_str()).collect();
                    return Err(bad(
                        v,
                        &format!(
                            "no such row of the clinic table; its rows are {}",
                            ids.join(", ")
                        ),
                    ));
                }
            }
            "panels" => {
                for p in v.split(',').map(str::trim) {
                    if !kind.panels().contains(&p) {
                        return Err(bad(
                            v,
                            &format!(
                                "'{p}' is not a panel of the {}; its panels are {}",
                                KINDS[kind as usize],
                                kind.panels().join(", ")
                            ),
                        ));
                    }
                }
            }
            "theme" => {
                if v != "dark" && v != "light" {
                    return Err(bad(
                        v,
                        "the theme is dark or light (without it the widget follows the book's)",
                    ));
                }
            }
            "hash" => {
                if HashMode::parse(v).is_none() {
                    return Err(bad(v, "the hash mode is link, on or off"));
                }
            }
            "ns" => {
                let ok = v.starts_with(|ch: char| ch.is_ascii_lowercase())
                    && v.chars()
                        .all(|ch| ch.is_ascii_lowercase() || ch.is_ascii_digit() || ch == '-');
                if !ok {
                    return Err(bad(
                        v,
                        "a prefix is lower-case letters, digits and '-', starting with a letter",
                    ));
                }
            }
            _ => unreachable!("every attribute of KINDS is matched above"),
        }
        attrs.push((name.to_string(), Some(v.trim().to_string())));
    }
    if !attrs.iter().any(|(k, _)| k == "hash") {
        attrs.push(("hash".into(), Some(hash.id().into())));
    }
    Ok(Widget { kind, attrs })
}

/// The widget's HTML block: its element in the `inloop-figure` wrapper, with a fallback
/// the page shows until the widget starts and without scripts. No blank line inside, so
/// Markdown keeps it one HTML block.
pub fn html(w: &Widget, data: &BookData) -> String {
    let mut open = format!("<{}", w.kind.tag());
    for (k, v) in &w.attrs {
        match v {
            Some(v) => open.push_str(&format!(" {k}=\"{}\"", escape_html(v))),
            None => open.push_str(&format!(" {k}")),
        }
    }
    open.push('>');
    let fallback = escape_html(&fallback_text(w, data));
    format!("<div class=\"inloop-figure\">\n{open}\n<p class=\"inloop-noscript\">{fallback}</p>\n</{}>\n</div>", w.kind.tag())
}

/// The fallback's text: what the widget shows, and the book seed's figures where they are known.
pub fn fallback_text(w: &Widget, data: &BookData) -> String {
    let attr = |k: &str| {
        w.attrs
            .iter()
            .find(|(n, _)| n == k)
            .and_then(|(_, v)| v.clone())
    };
    match w.kind {
        Kind::Clinic => {
            let sigma = attr("sigma-hit").and_then(|v| number(&v)).unwrap_or(c_default(data));
            let row = attr("row").and_then(|id| data.table.iter().find(|r| r.id == id))
                .or_else(|| data.table.iter().find(|r| r.id == "hand_tuned" && (r.claimed_sigma_hit - sigma).abs() < 1e-9));
            let figures = row.map(|r| {
                format!(
                    " On the book's seed {}, {}: held-out NLL {:.3}, ECE {:.4}, PIT χ² {:.0}, ESS {:.2}% after one update, posterior error {:.3} m.",
                    data.seed, r.label, r.nll, r.ece, r.pit_chi2, r.ess_percent, r.posterior_error
                )
            });
            format!(
                "The Calibration Clinic (interactive; it needs JavaScript): a beam model's claimed hit width σ_hit = {:.0} cm graded by the PIT, the reliability curve and what one update makes of twelve particle clouds.{}",
                sigma * 100.0,
                figures.unwrap_or_default()
            )
        }
        Kind::Tempering => "The Tempering Lab (interactive; it needs JavaScript): Monte Carlo localization with its likelihood raised to the power κ, a kidnapped robot and the effective sample size against the lemma's prediction.".to_string(),
        Kind::Trainer => "The Differentiable Filter Trainer (interactive; it needs JavaScript): a scalar Kalman filter learning its noise r and q by descent on the evidence of its own innovations.".to_string(),
    }
}

fn c_default(data: &BookData) -> f64 {
    data.constants.sigma_hit_default
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::directive::Arg;

    fn arg(name: &str, value: Option<&str>) -> Arg {
        Arg {
            name: name.into(),
            value: value.map(String::from),
        }
    }

    /// The names inside `static NAME = {...}` or `[...]` of a class in the web sources.
    fn js_names(file: &str, field: &str) -> Vec<String> {
        let path = format!("{}/../web/elements/{file}", env!("CARGO_MANIFEST_DIR"));
        let src = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let start = src
            .find(&format!("static {field} = "))
            .unwrap_or_else(|| panic!("{file} has no static {field}"));
        let body = &src[start..];
        let end = body.find(['}', ']']).expect("the literal closes");
        let body = &body[..end];
        let mut names = Vec::new();
        for part in body[body.find(['{', '[']).unwrap() + 1..].split(',') {
            let name = part.split(':').next().unwrap().trim().trim_matches('"');
            if !name.is_empty() {
                names.push(name.to_string());
            }
        }
        names
    }

    #[test]
    fn the_attribute_and_panel_lists_are_the_elements_own() {
        for (kind, file) in [
            (Kind::Clinic, "clinic.mjs"),
            (Kind::Tempering, "tempering.mjs"),
            (Kind::Trainer, "trainer.mjs"),
        ] {
            assert_eq!(
                js_names(file, "attributes"),
                kind.attributes(),
                "{file}'s attributes"
            );
            assert_eq!(
                js_names(file, "panelNames"),
                kind.panels(),
                "{file}'s panels"
            );
        }
        assert_eq!(js_names("base.mjs", "baseAttributes"), BASE_ATTRIBUTES);
    }

    #[test]
    fn arguments_are_checked_and_written() {
        let data = BookData::embedded().unwrap();
        let w = widget(
            Kind::Clinic,
            &[
                arg("sigma-hit", Some("0.12")),
                arg("seed", Some("3")),
                arg("panels", Some("reliability,ess")),
                arg("paused", None),
            ],
            HashMode::Link,
            &data,
        )
        .unwrap();
        assert!(!w.grades());
        let h = html(&w, &data);
        assert!(h.starts_with("<div class=\"inloop-figure\">\n<inloop-clinic sigma-hit=\"0.12\" seed=\"3\" panels=\"reliability,ess\" paused hash=\"link\">\n<p class=\"inloop-noscript\">"), "{h}");
        assert!(!h.contains("\n\n"), "one HTML block: {h}");
        let plain = widget(Kind::Clinic, &[], HashMode::On, &data).unwrap();
        assert!(plain.grades());
        assert!(
            html(&plain, &data).contains("ECE 0.1036"),
            "the book seed's figures in the fallback"
        );
        let t = widget(
            Kind::Trainer,
            &[arg("cheat", None), arg("hash", Some("off"))],
            HashMode::Link,
            &data,
        )
        .unwrap();
        assert_eq!(
            t.attrs,
            vec![
                ("cheat".to_string(), Some("true".to_string())),
                ("hash".to_string(), Some("off".to_string()))
            ]
        );
        let err = |k: Kind, a: &[Arg]| widget(k, a, HashMode::Link, &data).unwrap_err().to_string();
        assert_eq!(
            err(Kind::Clinic, &[arg("sigma-hit", Some("0.5"))]),
            "sigma-hit=0.5: must be a number from 0.01 to 0.3 (metres)"
        );
        assert!(err(Kind::Clinic, &[arg("sigma", Some("0.05"))]).starts_with("the clinic has no attribute 'sigma'; its attributes are sigma-hit, seed, row, panels"));
        assert!(
            err(Kind::Clinic, &[arg("row", Some("best"))]).contains("its rows are hand_tuned, em,")
        );
        assert!(err(Kind::Tempering, &[arg("panels", Some("map,plot"))])
            .contains("'plot' is not a panel of the tempering"));
        assert!(err(Kind::Tempering, &[arg("particles", Some("5"))]).contains("from 10 to 20000"));
        assert!(err(Kind::Trainer, &[arg("lr", None)]).contains("'lr' needs a value"));
        assert!(err(
            Kind::Trainer,
            &[arg("seed", Some("1")), arg("seed", Some("2"))]
        )
        .contains("given twice"));
        assert!(
            err(Kind::Trainer, &[arg("paused", Some("yes"))]).contains("a flag is written alone")
        );
        assert!(err(Kind::Clinic, &[arg("ns", Some("Clinic 2"))]).contains("lower-case"));
    }
}
