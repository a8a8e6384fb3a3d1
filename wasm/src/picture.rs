//! The Clinic's pictures on their way from the worker to the page.
//!
//! On the page the Clinic's state ([`crate::clinic::ClinicVm`]) lives in a Web Worker, so
//! a slider move or a new seed never blocks the page; the drawing stays on the page, whose
//! module holds all the plotting (each module keeps its size budget) and its canvases. What a drawing needs crosses between the two
//! as one flat array of numbers: the clouds' particles once per seed
//! ([`ClinicGeometry`]), and for every model shown its calibration plots and the clouds'
//! weights ([`ClinicPicture`]). [`ClinicViewVm`] is the page's half: it keeps the last
//! geometry and picture and hands them to `draw`.
//!
//! Every count read back is checked against the numbers left before anything is
//! allocated, so a damaged array is an error, never a panic.

use inloop_lab::world::Se2;

use crate::error::{WidgetError, WidgetResult};
use crate::map::MapRects;

/// The clouds' true poses and particles, sent once per seed.
#[derive(Debug, Clone, PartialEq)]
pub struct ClinicGeometry {
    /// Each cloud's truth and particles.
    pub clouds: Vec<(Se2, Vec<Se2>)>,
}

/// What the Clinic draws for one model: the reliability curve, the PIT histogram and the
/// clouds' weights after one update.
#[derive(Debug, Clone, PartialEq)]
pub struct ClinicPicture {
    /// Expected calibration error (the reliability plot's title).
    pub ece: f64,
    /// PIT chi2 (the histogram's title).
    pub pit_chi2: f64,
    /// Readings graded.
    pub n: usize,
    /// (nominal, empirical) coverage per bin.
    pub reliability: Vec<(f64, f64)>,
    /// PIT counts per bin.
    pub pit_histogram: Vec<usize>,
    /// Each cloud's normalized weights.
    pub weights: Vec<Vec<f64>>,
    /// Each cloud's weighted mean position.
    pub means: Vec<(f64, f64)>,
}

/// Most clouds, particles per cloud and histogram bins an array may announce.
const MAX_ITEMS: usize = 1 << 20;

/// Reads a flat array front to back, naming what is missing or malformed.
struct Reader<'a> {
    data: &'a [f64],
    pos: usize,
    what: &'static str,
}

impl<'a> Reader<'a> {
    fn new(data: &'a [f64], what: &'static str) -> Reader<'a> {
        Reader { data, pos: 0, what }
    }

    fn err(&self, field: &str) -> WidgetError {
        WidgetError::new(format!(
            "{}: {field} is missing or malformed at entry {} of {}",
            self.what,
            self.pos,
            self.data.len()
        ))
    }

    fn number(&mut self, field: &str) -> WidgetResult<f64> {
        let v = *self.data.get(self.pos).ok_or_else(|| self.err(field))?;
        self.pos += 1;
        Ok(v)
    }

    /// A count of items that each take `width` further entries, checked against the
    /// entries left before anything is allocated.
    fn count(&mut self, field: &str, width: usize) -> WidgetResult<usize> {
        let v = self.number(field)?;
        let left = self.data.len() - self.pos;
        if !(0.0..=MAX_ITEMS as f64).contains(&v) || v.fract() != 0.0 || v as usize * width > left {
            self.pos -= 1;
            return Err(self.err(field));
        }
        Ok(v as usize)
    }

    fn pose(&mut self, field: &str) -> WidgetResult<Se2> {
        Ok(Se2 {
            x: self.number(field)?,
            y: self.number(field)?,
            theta: self.number(field)?,
        })
    }

    fn finish(&self) -> WidgetResult<()> {
        if self.pos == self.data.len() {
            Ok(())
        } else {
            Err(WidgetError::new(format!(
                "{}: {} entries left over after entry {}",
                self.what,
                self.data.len() - self.pos,
                self.pos
            )))
        }
    }
}

fn push_pose(out: &mut Vec<f64>, p: &Se2) {
    out.extend_from_slice(&[p.x, p.y, p.theta]);
}

impl ClinicGeometry {
    /// `[clouds, then per cloud: truth x y theta, m, m particles as x y theta]`.
    pub fn to_flat(&self) -> Vec<f64> {
        let mut out = vec![self.clouds.len() as f64];
        for (truth, particles) in &self.clouds {
            push_pose(&mut out, truth);
            out.push(particles.len() as f64);
            for p in particles {
                push_pose(&mut out, p);
            }
        }
        out
    }

    /// Reads [`ClinicGeometry::to_flat`]'s array back.
    pub fn from_flat(data: &[f64]) -> WidgetResult<ClinicGeometry> {
        let mut r = Reader::new(data, "clinic geometry");
        let n = r.count("cloud count", 4)?;
        let mut clouds = Vec::with_capacity(n);
        for _ in 0..n {
            let truth = r.pose("truth")?;
            let m = r.count("particle count", 3)?;
            let particles = (0..m)
                .map(|_| r.pose("particle"))
                .collect::<WidgetResult<Vec<_>>>()?;
            clouds.push((truth, particles));
        }
        r.finish()?;
        Ok(ClinicGeometry { clouds })
    }
}

impl ClinicPicture {
    /// `[ece, chi2, n, bins, bins x (nominal, empirical), bins, bins counts, clouds, then
    /// per cloud: m, m weights, mean x, mean y]`.
    pub fn to_flat(&self) -> Vec<f64> {
        let mut out = vec![self.ece, self.pit_chi2, self.n as f64];
        out.push(self.reliability.len() as f64);
        for &(a, b) in &self.reliability {
            out.extend_from_slice(&[a, b]);
        }
        out.push(self.pit_histogram.len() as f64);
        out.extend(self.pit_histogram.iter().map(|&c| c as f64));
        out.push(self.weights.len() as f64);
        for (w, m) in self.weights.iter().zip(&self.means) {
            out.push(w.len() as f64);
            out.extend_from_slice(w);
            out.extend_from_slice(&[m.0, m.1]);
        }
        out
    }

    /// Reads [`ClinicPicture::to_flat`]'s array back.
    pub fn from_flat(data: &[f64]) -> WidgetResult<ClinicPicture> {
        let mut r = Reader::new(data, "clinic picture");
        let ece = r.number("ECE")?;
        let pit_chi2 = r.number("chi2")?;
        let n = r.count("reading count", 0)?;
        let bins = r.count("reliability bins", 2)?;
        let reliability = (0..bins)
            .map(|_| Ok((r.number("coverage")?, r.number("coverage")?)))
            .collect::<WidgetResult<Vec<_>>>()?;
        let bins = r.count("histogram bins", 1)?;
        let pit_histogram = (0..bins)
            .map(|_| r.count("bin count", 0))
            .collect::<WidgetResult<Vec<_>>>()?;
        let clouds = r.count("cloud count", 3)?;
        let (mut weights, mut means) = (Vec::with_capacity(clouds), Vec::with_capacity(clouds));
        for _ in 0..clouds {
            let m = r.count("weight count", 1)?;
            weights.push(
                (0..m)
                    .map(|_| r.number("weight"))
                    .collect::<WidgetResult<Vec<_>>>()?,
            );
            means.push((r.number("mean")?, r.number("mean")?));
        }
        r.finish()?;
        Ok(ClinicPicture {
            ece,
            pit_chi2,
            n,
            reliability,
            pit_histogram,
            weights,
            means,
        })
    }
}

/// The page's half of the Clinic: the Apartment's walls, the seed's clouds and the last
/// picture the worker sent.
#[derive(Debug, Clone)]
pub struct ClinicViewVm {
    map: MapRects,
    geometry: Option<ClinicGeometry>,
    picture: Option<ClinicPicture>,
}

impl Default for ClinicViewVm {
    fn default() -> ClinicViewVm {
        ClinicViewVm::new()
    }
}

impl ClinicViewVm {
    /// Nothing to draw yet; the walls of the Apartment (the same on every seed).
    pub fn new() -> ClinicViewVm {
        ClinicViewVm {
            map: MapRects::from_grid(&inloop_lab::apartment()),
            geometry: None,
            picture: None,
        }
    }

    /// A new seed's clouds; the old picture no longer belongs to them and is dropped.
    pub fn set_geometry(&mut self, data: &[f64]) -> WidgetResult<()> {
        self.geometry = Some(ClinicGeometry::from_flat(data)?);
        self.picture = None;
        Ok(())
    }

    /// The picture of the model now shown; its clouds must be the geometry's.
    pub fn show(&mut self, data: &[f64]) -> WidgetResult<()> {
        let picture = ClinicPicture::from_flat(data)?;
        let geometry = self
            .geometry
            .as_ref()
            .ok_or_else(|| WidgetError::new("a clinic picture arrived before its clouds"))?;
        let fits = picture.weights.len() == geometry.clouds.len()
            && picture
                .weights
                .iter()
                .zip(&geometry.clouds)
                .all(|(w, (_, p))| w.len() == p.len());
        if !fits {
            return Err(WidgetError::new(
                "the clinic picture's weights do not match the clouds on show",
            ));
        }
        self.picture = Some(picture);
        Ok(())
    }

    /// The walls.
    pub fn map(&self) -> &MapRects {
        &self.map
    }

    /// The clouds and the picture, once both have arrived.
    pub fn ready(&self) -> Option<(&ClinicGeometry, &ClinicPicture)> {
        Some((self.geometry.as_ref()?, self.picture.as_ref()?))
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    fn pose(k: f64) -> Se2 {
        Se2 {
            x: k,
            y: 2.0 * k,
            theta: -k,
        }
    }

    fn sample() -> (ClinicGeometry, ClinicPicture) {
        let geometry = ClinicGeometry {
            clouds: vec![
                (pose(1.0), vec![pose(2.0), pose(3.0)]),
                (pose(4.0), vec![pose(5.0)]),
            ],
        };
        let picture = ClinicPicture {
            ece: 0.1,
            pit_chi2: 42.0,
            n: 7,
            reliability: vec![(0.5, 0.4), (1.0, 1.0)],
            pit_histogram: vec![3, 4],
            weights: vec![vec![0.25, 0.75], vec![1.0]],
            means: vec![(2.75, 5.5), (5.0, 10.0)],
        };
        (geometry, picture)
    }

    /// What goes out of the worker comes back the same, and the page's half accepts a
    /// picture only for the clouds it holds.
    #[test]
    fn pictures_round_trip_and_must_match_their_clouds() {
        let (geometry, picture) = sample();
        assert_eq!(
            ClinicGeometry::from_flat(&geometry.to_flat()).unwrap(),
            geometry
        );
        assert_eq!(
            ClinicPicture::from_flat(&picture.to_flat()).unwrap(),
            picture
        );
        let mut view = ClinicViewVm::new();
        assert!(
            view.show(&picture.to_flat()).is_err(),
            "a picture before its clouds"
        );
        view.set_geometry(&geometry.to_flat()).unwrap();
        assert!(view.ready().is_none());
        view.show(&picture.to_flat()).unwrap();
        assert_eq!(view.ready().unwrap().1, &picture);
        let other = ClinicPicture {
            weights: vec![vec![1.0], vec![1.0]],
            ..picture.clone()
        };
        assert!(view.show(&other.to_flat()).is_err());
    }

    /// A damaged array is an error naming what is wrong, never a panic or a huge allocation.
    #[test]
    fn damaged_arrays_are_refused() {
        let (geometry, picture) = sample();
        let flat = picture.to_flat();
        for cut in 0..flat.len() {
            assert!(
                ClinicPicture::from_flat(&flat[..cut]).is_err(),
                "cut at {cut}"
            );
        }
        let mut long = flat.clone();
        long.push(0.0);
        let e = ClinicPicture::from_flat(&long).unwrap_err();
        assert!(e.0.contains("left over"), "{e}");
        let mut huge = geometry.to_flat();
        huge[0] = 1e12;
        let e = ClinicGeometry::from_flat(&huge).unwrap_err();
        assert!(e.0.contains("cloud count"), "{e}");
        let mut fractional = geometry.to_flat();
        fractional[4] = 1.5;
        assert!(ClinicGeometry::from_flat(&fractional).is_err());
        assert!(ClinicGeometry::from_flat(&[f64::NAN]).is_err());
    }
}
