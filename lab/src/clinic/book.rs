//! What the chapter prints, typed once: a [`Figure`] is a number as the chapter spells it,
//! a [`Book`] is the relation our figure must bear to it, and [`BookRow`] is one row of the
//! chapter's clinic table with the line it stands on. The claims register judges our
//! numbers by these values and renders its "book" column from them, so the two cannot
//! drift apart.

use alloc::string::String;

use inloop_files::decimal::parse_decimal;

use super::rows::ClinicRow;

/// Relative tolerance for a claim the chapter states as "about X": |ours - X| <= 20% of |X|.
pub const ABOUT_REL_TOL: f64 = 0.20;

/// A number as the chapter prints it (`"0.107"`, `"1/3"`, `"-0.923"`), with the unit and
/// the aside that follow it in the book column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Figure {
    /// The digits as printed: a decimal or a fraction `a/b`.
    pub printed: &'static str,
    /// A unit after the number (`"m"`, `"nats"`), or empty.
    pub unit: &'static str,
    /// An aside after the number (`"(60% larger)"`), or empty.
    pub note: &'static str,
}

impl Figure {
    /// The figure `printed`, with no unit or aside.
    pub const fn new(printed: &'static str) -> Figure {
        Figure {
            printed,
            unit: "",
            note: "",
        }
    }

    /// The same figure followed by `unit`.
    pub const fn unit(self, unit: &'static str) -> Figure {
        Figure { unit, ..self }
    }

    /// The same figure followed by `note`.
    pub const fn note(self, note: &'static str) -> Figure {
        Figure { note, ..self }
    }

    /// Its value: the decimal (`e` notation allowed), or the quotient of a fraction; NaN if it
    /// is neither (a test parses every figure of the register).
    pub fn value(&self) -> f64 {
        let parse = |text: &str| parse_decimal(text.trim()).unwrap_or(f64::NAN);
        match self.printed.split_once('/') {
            Some((a, b)) => parse(a) / parse(b),
            None => parse(self.printed),
        }
    }

    /// Half a unit in the last printed digit: how far a value may sit from the figure and
    /// still print as it (`"2.265512"` gives 5e-7). For a fraction `a/b` ("a third"), half
    /// the least distance between two fractions of denominator at most `b`, `1/(2 b^2)`: the
    /// values nearer to `a/b` than to any such neighbour.
    pub fn half_unit(&self) -> f64 {
        if let Some((_, b)) = self.printed.split_once('/') {
            let b = parse_decimal(b.trim()).unwrap_or(f64::NAN);
            return 0.5 / (b * b);
        }
        let mantissa = self.printed.split(['e', 'E']).next().unwrap_or("");
        let exponent: i32 = self
            .printed
            .split(['e', 'E'])
            .nth(1)
            .and_then(|e| e.parse().ok())
            .unwrap_or(0);
        let decimals = mantissa.split('.').nth(1).map_or(0, |d| d.len()) as i32;
        0.5 * libm::pow(10.0, (exponent - decimals) as f64)
    }

    fn render(&self) -> String {
        let mut text = String::from(self.printed);
        for part in [self.unit, self.note] {
            if !part.is_empty() {
                text.push(' ');
                text.push_str(part);
            }
        }
        text
    }
}

/// What the chapter says about a quantity: its figure and the relation ours must bear to it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Book {
    /// A figure the chapter states flatly ("is 0.107"): one computation must print as it;
    /// over seeds it must lie inside our 95% interval (`verdict::judge`).
    Stated(Figure),
    /// "about X", said so by the chapter: within [`ABOUT_REL_TOL`] of X.
    About(Figure),
    /// "about X" where 20% means nothing (a coverage, a quantity with a floor): within the
    /// band `[lo, hi]` the claim names, with its reason in the claim's reading.
    Band(Figure, f64, f64),
    /// "= X": the value prints as the figure (within half a unit of its last digit).
    Printed(Figure),
    /// "over X": strictly above X.
    Over(Figure),
    /// "> X".
    Above(Figure),
    /// "< X".
    Below(Figure),
    /// ">= X".
    AtLeast(Figure),
    /// ">= X", allowing a shortfall of at most the given rounding (a sum's last bits).
    AtLeastUpTo(Figure, f64),
    /// "<= X".
    AtMost(Figure),
    /// "X exactly".
    Exactly(Figure),
    /// "about X", read as: nearer to X than to Y.
    NearerThan(Figure, Figure),
}

impl Book {
    /// "about X".
    pub const fn about(printed: &'static str) -> Book {
        Book::About(Figure::new(printed))
    }

    /// The chapter's figure.
    pub fn figure(&self) -> Figure {
        match *self {
            Book::Stated(f)
            | Book::About(f)
            | Book::Band(f, ..)
            | Book::Printed(f)
            | Book::Over(f)
            | Book::Above(f)
            | Book::Below(f)
            | Book::AtLeast(f)
            | Book::AtLeastUpTo(f, _)
            | Book::AtMost(f)
            | Book::Exactly(f)
            | Book::NearerThan(f, _) => f,
        }
    }

    /// The book column's text (also its `Display`).
    pub fn text(&self) -> String {
        if let Book::Band(_, lo, hi) = self {
            return alloc::format!("about {} (band [{lo}, {hi}])", self.figure().render());
        }
        let (prefix, suffix) = match self {
            Book::Stated(_) | Book::Band(..) => ("", ""),
            Book::About(_) => ("about ", ""),
            Book::NearerThan(..) => ("about ", ""),
            Book::Printed(_) => ("= ", ""),
            Book::Over(_) => ("over ", ""),
            Book::Above(_) => ("> ", ""),
            Book::Below(_) => ("< ", ""),
            Book::AtLeast(_) | Book::AtLeastUpTo(..) => (">= ", ""),
            Book::AtMost(_) => ("<= ", ""),
            Book::Exactly(_) => ("", " exactly"),
        };
        alloc::format!("{prefix}{}{suffix}", self.figure().render())
    }

    /// Whether one computation's `value` bears the stated relation to the chapter's figure
    /// (never for a non-finite `value`): the rule for one draw, ours or the chapter's own
    /// numbers alike. A flat figure must print as the book's (its rounding is all the
    /// uncertainty one computation has).
    pub fn holds(&self, value: f64) -> bool {
        let holds = match self {
            Book::Stated(f) => (value - f.value()).abs() <= f.half_unit(),
            Book::Band(_, lo, hi) => value >= *lo && value <= *hi,
            Book::About(f) => {
                let book = f.value();
                (value - book).abs() <= ABOUT_REL_TOL * book.abs()
            }
            Book::Printed(f) => (value - f.value()).abs() <= f.half_unit(),
            Book::Over(f) | Book::Above(f) => value > f.value(),
            Book::Below(f) => value < f.value(),
            Book::AtLeast(f) => value >= f.value(),
            Book::AtLeastUpTo(f, rounding) => value >= f.value() - rounding,
            Book::AtMost(f) => value <= f.value(),
            Book::Exactly(f) => value == f.value(),
            Book::NearerThan(near, far) => {
                (value - near.value()).abs() < (value - far.value()).abs()
            }
        };
        holds && value.is_finite()
    }
}

impl core::fmt::Display for Book {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.pad(&self.text())
    }
}

/// The chapter's printed numbers for one row of its clinic table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BookRow {
    /// The line of the chapter the row stands on.
    pub line: u32,
    /// Claimed sigma_hit (m).
    pub sigma_hit: Figure,
    /// Held-out NLL (nats per beam).
    pub nll: Figure,
    /// ECE.
    pub ece: Figure,
    /// ESS after one update (% of particles).
    pub ess_percent: Figure,
    /// Posterior error (m).
    pub posterior_error: Figure,
}

/// One of the table's five columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Column {
    /// Claimed sigma_hit (m).
    SigmaHit,
    /// Held-out NLL.
    Nll,
    /// ECE.
    Ece,
    /// ESS after one update (%).
    EssPercent,
    /// Posterior error (m).
    PosteriorError,
}

impl Column {
    /// The five columns in the table's order.
    pub const ALL: [Column; 5] = [
        Column::SigmaHit,
        Column::Nll,
        Column::Ece,
        Column::EssPercent,
        Column::PosteriorError,
    ];

    /// A stable identifier.
    pub fn id(self) -> &'static str {
        match self {
            Column::SigmaHit => "sigma_hit",
            Column::Nll => "nll",
            Column::Ece => "ece",
            Column::EssPercent => "ess_percent",
            Column::PosteriorError => "posterior_error",
        }
    }
}

impl BookRow {
    /// The figure in `column`.
    pub fn get(&self, column: Column) -> Figure {
        match column {
            Column::SigmaHit => self.sigma_hit,
            Column::Nll => self.nll,
            Column::Ece => self.ece,
            Column::EssPercent => self.ess_percent,
            Column::PosteriorError => self.posterior_error,
        }
    }
}

/// The line the chapter's table header stands on; its six rows follow it.
pub const BOOK_TABLE_LINE: u32 = 750;

/// The chapter's printed numbers for `row` (none for the learned rows: the chapter's table
/// has no learned row), as printed on lines 751-756.
pub fn book_row(row: ClinicRow) -> Option<BookRow> {
    let (line, sigma_hit, nll, ece, ess_percent, posterior_error) = match row {
        ClinicRow::HandTuned => (751, "0.050", "0.937", "0.1074", "0.99", "0.292"),
        ClinicRow::Em => (752, "0.112", "0.290", "0.0286", "1.20", "0.170"),
        ClinicRow::BestNllWidth => (753, "0.113", "0.352", "0.0248", "1.20", "0.172"),
        ClinicRow::TemperatureNll => (754, "0.115", "0.352", "0.0226", "1.23", "0.171"),
        ClinicRow::TemperatureEce => (755, "0.142", "0.381", "0.0143", "1.62", "0.162"),
        ClinicRow::TrueSensor => (756, "0.110", "0.223", "0.0209", "1.18", "0.157"),
        ClinicRow::Learned | ClinicRow::LearnedTemperature => return None,
    };
    Some(BookRow {
        line,
        sigma_hit: Figure::new(sigma_hit).unit("m"),
        nll: Figure::new(nll),
        ece: Figure::new(ece),
        ess_percent: Figure::new(ess_percent).unit("%"),
        posterior_error: Figure::new(posterior_error).unit("m"),
    })
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn figures_render_and_judge() {
        assert_eq!(Book::about("0.107").text(), "about 0.107");
        assert_eq!(
            Book::About(Figure::new("0.112").unit("m")).text(),
            "about 0.112 m"
        );
        assert_eq!(
            Book::About(Figure::new("1.60").note("(60% larger)")).text(),
            "about 1.60 (60% larger)"
        );
        assert_eq!(Book::Exactly(Figure::new("0")).text(), "0 exactly");
        assert_eq!(Book::Over(Figure::new("1400")).text(), "over 1400");
        assert!((Figure::new("1/3").value() - 1.0 / 3.0).abs() < 1e-16);
        assert_eq!(Figure::new("3e-5").value(), 3e-5);
        assert!(Figure::new("x").value().is_nan());
        // Half a unit in the last place.
        assert!((Figure::new("2.265512").half_unit() - 5e-7).abs() < 1e-20);
        assert!((Figure::new("1400").half_unit() - 0.5).abs() < 1e-15);
        assert!((Figure::new("3e-5").half_unit() - 5e-6).abs() < 1e-20);
        assert!((Figure::new("1/3").half_unit() - 1.0 / 18.0).abs() < 1e-16);
        assert!(Book::Printed(Figure::new("1.41")).holds(core::f64::consts::SQRT_2));
        assert!(!Book::Printed(Figure::new("1.41")).holds(1.416));
        // 20% either side of the figure, and never for a NaN of ours.
        assert!(Book::about("0.1").holds(0.119) && !Book::about("0.1").holds(0.121));
        // A flat figure prints as the book's; a band is a band.
        assert_eq!(Book::Stated(Figure::new("0.107")).text(), "0.107");
        assert!(Book::Stated(Figure::new("0.107")).holds(0.10749));
        assert!(!Book::Stated(Figure::new("0.107")).holds(0.1076));
        let band = Book::Band(Figure::new("1"), 1.0, 1.5);
        assert_eq!(band.text(), "about 1 (band [1, 1.5])");
        assert!(band.holds(1.49) && !band.holds(1.51));
        assert!(Book::about("-0.5").holds(-0.41) && !Book::about("-0.5").holds(-0.39));
        assert!(!Book::Below(Figure::new("0")).holds(f64::NAN));
        assert!(Book::AtLeastUpTo(Figure::new("0"), 1e-12).holds(-1e-16));
        assert!(!Book::AtLeastUpTo(Figure::new("0"), 1e-12).holds(-1e-9));
        let nearer = Book::NearerThan(Figure::new("0.30"), Figure::new("0.50"));
        assert!(nearer.holds(0.39) && !nearer.holds(0.41));
    }

    #[test]
    fn the_table_is_the_chapters() {
        // Every printed cell parses, and the rows stand on the lines after the header.
        for (i, row) in ClinicRow::ALL
            .iter()
            .filter_map(|&r| book_row(r))
            .enumerate()
        {
            assert_eq!(row.line, BOOK_TABLE_LINE + 1 + i as u32);
            for column in Column::ALL {
                assert!(row.get(column).value().is_finite(), "{row:?}");
            }
        }
        assert_eq!(
            book_row(ClinicRow::HandTuned).unwrap().ece.printed,
            "0.1074"
        );
    }
}
