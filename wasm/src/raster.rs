//! Whole-pixel squares filled into one RGBA image, for maps with many dots
//! ([`crate::paint::dots`]): the browser draws one image far faster than it rasterises a
//! path of thousands of squares (20,000 of them: about 25 ms of the frame's commit, on top
//! of one canvas call per square).

/// A square on whole backing pixels: its left and top edges and its side (pixels).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Square {
    /// Left edge.
    pub x: i64,
    /// Top edge.
    pub y: i64,
    /// Side, at least 1.
    pub side: i64,
}

/// The most pixels one image of squares may cover (16 MiB of RGBA); beyond it the squares
/// are drawn as a path. A map canvas at twice its CSS size is about 1.4 million.
pub const MAX_RASTER_PIXELS: u64 = 1 << 22;

/// An RGBA image (row-major, not premultiplied) whose top-left pixel is (x, y) of the canvas.
#[derive(Debug, PartialEq, Eq)]
pub struct Image {
    /// Left edge on the canvas.
    pub x: i64,
    /// Top edge on the canvas.
    pub y: i64,
    /// Width (pixels).
    pub width: u32,
    /// Height (pixels).
    pub height: u32,
    /// `4 * width * height` bytes.
    pub rgba: Vec<u8>,
}

/// The part of `s` on a canvas of `width` x `height`, as [x0, x1) x [y0, y1), if any.
fn clip(s: &Square, width: u32, height: u32) -> Option<(i64, i64, i64, i64)> {
    let (x0, y0) = (s.x.max(0), s.y.max(0));
    let x1 = s.x.saturating_add(s.side).min(i64::from(width));
    let y1 = s.y.saturating_add(s.side).min(i64::from(height));
    (x0 < x1 && y0 < y1).then_some((x0, y0, x1, y1))
}

/// `squares` clipped to a canvas of `width` x `height` and filled with `rgba` on
/// transparent pixels, in the smallest image holding them all (a pixel covered twice is
/// filled once, as one path's fill would). None when no square reaches the canvas or the
/// image would cover more than [`MAX_RASTER_PIXELS`].
pub fn rasterize(squares: &[Square], width: u32, height: u32, rgba: [u8; 4]) -> Option<Image> {
    let (bx0, by0, bx1, by1) = squares
        .iter()
        .filter_map(|s| clip(s, width, height))
        .reduce(|a, b| (a.0.min(b.0), a.1.min(b.1), a.2.max(b.2), a.3.max(b.3)))?;
    let (w, h) = ((bx1 - bx0) as u64, (by1 - by0) as u64);
    if w * h > MAX_RASTER_PIXELS {
        return None;
    }
    let mut pixels = vec![0u8; (4 * w * h) as usize];
    for (x0, y0, x1, y1) in squares.iter().filter_map(|s| clip(s, width, height)) {
        for y in y0..y1 {
            let start = 4 * (((y - by0) as u64) * w + (x0 - bx0) as u64) as usize;
            let end = start + 4 * (x1 - x0) as usize;
            if let Some(run) = pixels.get_mut(start..end) {
                for px in run.chunks_exact_mut(4) {
                    px.copy_from_slice(&rgba);
                }
            }
        }
    }
    Some(Image {
        x: bx0,
        y: by0,
        width: w as u32,
        height: h as u32,
        rgba: pixels,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator for the squares (the test's own, not the engine's).
    fn lcg(state: &mut u64) -> i64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*state >> 33) as i64
    }

    #[test]
    fn every_pixel_is_filled_exactly_when_some_square_covers_it() {
        let (width, height) = (53u32, 41u32);
        let color = [10, 20, 30, 128];
        let mut state = 7;
        for round in 0..200 {
            let n = 1 + (round % 40);
            let squares: Vec<Square> = (0..n)
                .map(|_| Square {
                    x: lcg(&mut state) % 70 - 10,
                    y: lcg(&mut state) % 60 - 10,
                    side: 1 + lcg(&mut state) % 6,
                })
                .collect();
            let covered = |x: i64, y: i64| {
                squares
                    .iter()
                    .any(|s| x >= s.x && x < s.x + s.side && y >= s.y && y < s.y + s.side)
            };
            let image = rasterize(&squares, width, height, color);
            let any = (0..height as i64).any(|y| (0..width as i64).any(|x| covered(x, y)));
            let Some(image) = image else {
                assert!(!any, "round {round}: squares on the canvas, but no image");
                continue;
            };
            assert_eq!(image.rgba.len(), 4 * (image.width * image.height) as usize);
            for y in 0..height as i64 {
                for x in 0..width as i64 {
                    let inside = x >= image.x
                        && x < image.x + image.width as i64
                        && y >= image.y
                        && y < image.y + image.height as i64;
                    let got = if inside {
                        let i = 4 * ((y - image.y) * image.width as i64 + (x - image.x)) as usize;
                        [
                            image.rgba[i],
                            image.rgba[i + 1],
                            image.rgba[i + 2],
                            image.rgba[i + 3],
                        ]
                    } else {
                        [0; 4]
                    };
                    let want = if covered(x, y) { color } else { [0; 4] };
                    assert_eq!(got, want, "round {round}, pixel ({x}, {y})");
                }
            }
            // The image is the covered pixels' bounding box, no larger.
            let xs = (0..width as i64).filter(|&x| (0..height as i64).any(|y| covered(x, y)));
            let (min_x, max_x) = (xs.clone().min(), xs.max());
            assert_eq!(min_x, Some(image.x), "round {round}");
            assert_eq!(
                max_x,
                Some(image.x + image.width as i64 - 1),
                "round {round}"
            );
        }
    }

    #[test]
    fn no_image_off_the_canvas_or_past_the_pixel_limit() {
        let off = [
            Square {
                x: -5,
                y: 3,
                side: 5,
            },
            Square {
                x: 100,
                y: 0,
                side: 3,
            },
        ];
        assert_eq!(rasterize(&off, 100, 100, [1, 2, 3, 4]), None);
        let far = [
            Square {
                x: 0,
                y: 0,
                side: 1,
            },
            Square {
                x: 4999,
                y: 4999,
                side: 1,
            },
        ];
        // Two corners of a 5000 x 5000 canvas: an image of 25 million pixels, past the limit.
        assert_eq!(rasterize(&far, 5000, 5000, [1, 2, 3, 4]), None);
        let near = [
            Square {
                x: 0,
                y: 0,
                side: 1,
            },
            Square {
                x: 1999,
                y: 1999,
                side: 1,
            },
        ];
        assert!(rasterize(&near, 5000, 5000, [1, 2, 3, 4]).is_some());
    }
}
