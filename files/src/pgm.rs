//! Netpbm graymaps (PGM), the image half of a ROS map: binary `P5` with 8-bit samples
//! (maxval 1..=255) or 16-bit big-endian samples (maxval 256..=65535), and ASCII `P2`.
//!
//! Header rules follow the netpbm spec: the magic, then width, height and maxval as ASCII
//! decimals separated by whitespace (space, tab, CR, LF, VT, FF), with `#` comments running
//! to the end of a line allowed between them; exactly one whitespace character (or a
//! comment ending in a line break) separates maxval from a `P5` raster. The raster must be
//! exactly width × height × (1 or 2) bytes. A `P2` raster is whitespace-separated decimals
//! (comments allowed), exactly width × height of them. Every sample must be ≤ maxval.
//! Images above [`MAX_MAP_CELLS`] pixels are refused from the header, before allocating.

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;

use super::error::{ErrorKind, Field, RobotFileError};
use super::text::show_bytes;

/// The most pixels (map cells) an image may have: 16,000,000, e.g. 4000 × 4000, which is
/// 200 m × 200 m at 5 cm. Checked from the header before any pixel memory is allocated.
pub const MAX_MAP_CELLS: usize = 16_000_000;

/// How the raster was stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PgmFormat {
    /// `P5`: binary samples.
    Binary,
    /// `P2`: ASCII decimal samples.
    Ascii,
}

/// A decoded graymap, rows in file order (row 0 is the TOP of the image).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Pgm {
    width: u32,
    height: u32,
    maxval: u16,
    format: PgmFormat,
    pixels: Vec<u16>,
}

impl Pgm {
    /// Columns.
    pub fn width(&self) -> u32 {
        self.width
    }
    /// Rows.
    pub fn height(&self) -> u32 {
        self.height
    }
    /// The header's maxval (1..=65535): the value of white.
    pub fn maxval(&self) -> u16 {
        self.maxval
    }
    /// `P5` or `P2`.
    pub fn format(&self) -> PgmFormat {
        self.format
    }
    /// The samples, row-major, row 0 at the top; each ≤ maxval; width × height of them.
    pub fn pixels(&self) -> &[u16] {
        &self.pixels
    }
}

fn field_err(
    kind: ErrorKind,
    file: &str,
    line: Option<usize>,
    field: &str,
    msg: String,
) -> RobotFileError {
    RobotFileError::new(
        kind,
        file,
        line,
        Some(Field::Header(field.to_string())),
        msg,
    )
}

fn is_pnm_ws(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\n' | b'\r' | 0x0b | 0x0c)
}

struct Reader<'b, 'f> {
    b: &'b [u8],
    pos: usize,
    line: usize,
    file: &'f str,
}

impl Reader<'_, '_> {
    fn skip_comment(&mut self) {
        while let Some(&c) = self.b.get(self.pos) {
            if c == b'\n' {
                break;
            }
            self.pos += 1;
        }
    }

    fn skip_ws_and_comments(&mut self) {
        while let Some(&c) = self.b.get(self.pos) {
            if c == b'#' {
                self.skip_comment();
            } else if is_pnm_ws(c) {
                if c == b'\n' {
                    self.line += 1;
                }
                self.pos += 1;
            } else {
                break;
            }
        }
    }

    /// Reads an unsigned decimal token named `field`, refusing values above `max`.
    fn number(&mut self, field: &str, what: &str, max: u32) -> Result<u32, RobotFileError> {
        self.skip_ws_and_comments();
        let start = self.pos;
        let mut v: u64 = 0;
        while let Some(&c) = self.b.get(self.pos) {
            if !c.is_ascii_digit() {
                break;
            }
            v = (v * 10 + u64::from(c - b'0')).min(u64::from(u32::MAX) + 1);
            self.pos += 1;
        }
        let line = Some(self.line);
        let next = self.b.get(self.pos).copied();
        if self.pos == start || next.is_some_and(|c| !is_pnm_ws(c) && c != b'#') {
            if start >= self.b.len() {
                return Err(field_err(
                    ErrorKind::Missing,
                    self.file,
                    line,
                    field,
                    format!("PGM header: '{field}' ({what}) is missing: the file ends first"),
                ));
            }
            let end = (start + 12).min(self.b.len());
            return Err(field_err(
                ErrorKind::Syntax,
                self.file,
                line,
                field,
                format!(
                    "PGM header: '{field}' ({what}) must be a decimal number, found {}",
                    show_bytes(self.b.get(start..end).unwrap_or(&[]))
                ),
            ));
        }
        if v > u64::from(max) {
            return Err(field_err(
                ErrorKind::Value,
                self.file,
                line,
                field,
                format!("PGM header: '{field}' ({what}) is {v}, above the largest allowed, {max}"),
            ));
        }
        Ok(v as u32)
    }
}

/// Parses a PGM (`P5` or `P2`) with the default [`MAX_MAP_CELLS`] limit.
pub fn parse_pgm(bytes: &[u8], file: &str) -> Result<Pgm, RobotFileError> {
    parse_pgm_with_limit(bytes, file, MAX_MAP_CELLS)
}

/// Parses a PGM (`P5` or `P2`), refusing images of more than `max_cells` pixels.
pub fn parse_pgm_with_limit(
    bytes: &[u8],
    file: &str,
    max_cells: usize,
) -> Result<Pgm, RobotFileError> {
    let magic = bytes.get(..2).unwrap_or(bytes);
    let format = match magic {
        b"P5" => PgmFormat::Binary,
        b"P2" => PgmFormat::Ascii,
        _ => {
            let hint = match magic {
                b"P6" | b"P3" => " (that is a colour PPM; save the map as a grayscale PGM)",
                b"P4" | b"P1" => " (that is a black-and-white PBM; save the map as a PGM)",
                b"P7" => " (that is a PAM; save the map as a plain PGM)",
                _ if bytes.starts_with(b"\x89PNG") => {
                    " (that is a PNG; only PGM maps are read here: convert it, e.g. \
                     `convert map.png map.pgm`, and point 'image' at the .pgm)"
                }
                _ if bytes.is_empty() => " (the file is empty)",
                _ => "",
            };
            return Err(field_err(
                ErrorKind::Syntax,
                file,
                Some(1),
                "magic",
                format!(
                    "not a PGM file: the magic number must be 'P5' (binary) or 'P2' (ASCII), found \
                     {}{hint}",
                    show_bytes(magic)
                ),
            ));
        }
    };
    let mut r = Reader {
        b: bytes,
        pos: 2,
        line: 1,
        file,
    };
    if r.b.get(2).is_some_and(|&c| !is_pnm_ws(c) && c != b'#') {
        return Err(field_err(
            ErrorKind::Syntax,
            file,
            Some(1),
            "magic",
            "PGM header: the magic 'P5'/'P2' must be followed by whitespace".to_string(),
        ));
    }
    let width = r.number("width", "image width in pixels", u32::MAX)?;
    let wline = r.line;
    let height = r.number("height", "image height in pixels", u32::MAX)?;
    let hline = r.line;
    let maxval = r.number("maxval", "the value of white", 65535)?;
    let mline = r.line;
    for (name, v, line) in [("width", width, wline), ("height", height, hline)] {
        if v == 0 {
            return Err(field_err(
                ErrorKind::Value,
                file,
                Some(line),
                name,
                format!("PGM header: '{name}' is 0; a map needs at least one pixel"),
            ));
        }
    }
    if maxval == 0 {
        return Err(field_err(
            ErrorKind::Value,
            file,
            Some(mline),
            "maxval",
            "PGM header: 'maxval' is 0; it must be 1..=65535".to_string(),
        ));
    }
    let cells = u64::from(width) * u64::from(height);
    if cells > max_cells as u64 {
        return Err(field_err(
            ErrorKind::Limit,
            file,
            Some(hline),
            "height",
            format!(
                "PGM header: 'width' × 'height' = {width} × {height} = {cells} pixels, more \
                 than the {max_cells} map cells allowed here"
            ),
        ));
    }
    let cells = cells as usize; // ≤ max_cells, a usize.
    let maxval16 = maxval as u16; // ≤ 65535, checked above.
    let pixels = match format {
        PgmFormat::Binary => {
            // Exactly one whitespace character (or a comment through its line break)
            // separates maxval from the raster.
            let cr_delimiter = r.b.get(r.pos) == Some(&b'\r');
            match r.b.get(r.pos) {
                Some(b'#') => {
                    r.skip_comment();
                    r.pos += 1;
                }
                Some(_) => r.pos += 1,
                None => {}
            }
            binary_raster(&r, (width, height, hline), cells, maxval16, cr_delimiter)?
        }
        PgmFormat::Ascii => ascii_raster(&mut r, width, cells, maxval16)?,
    };
    Ok(Pgm {
        width,
        height,
        maxval: maxval16,
        format,
        pixels,
    })
}

/// `size` is the header's `(width, height, line of height)`: a raster of the wrong length
/// is reported against that line, where the size it disagrees with is declared.
fn binary_raster(
    r: &Reader<'_, '_>,
    size: (u32, u32, usize),
    cells: usize,
    maxval: u16,
    cr_delimiter: bool,
) -> Result<Vec<u16>, RobotFileError> {
    let (width, height, size_line) = size;
    let bps = if maxval < 256 { 1 } else { 2 };
    let expected = cells * bps; // ≤ 2 × MAX-ish cells: no overflow for any usize ≥ 32 bits.
    let data = r.b.get(r.pos..).unwrap_or(&[]);
    if data.len() != expected {
        let diff = if data.len() > expected {
            format!("{} extra", data.len() - expected)
        } else {
            format!("{} missing", expected - data.len())
        };
        let hint = if cr_delimiter && data.len() == expected + 1 {
            "; the header ends in \"\\r\\n\", but a PGM allows one whitespace byte after maxval \
             (was it saved with Windows line endings?)"
        } else {
            ""
        };
        return Err(RobotFileError::new(
            ErrorKind::Length,
            r.file,
            Some(size_line),
            Some(Field::Header("pixels".to_string())),
            format!(
                "PGM pixel data disagrees with the header's size: expected {expected} bytes \
                 ({width} × {height} × {bps} byte{}), found {} ({diff}){hint}",
                if bps == 1 { "" } else { "s" },
                data.len()
            ),
        ));
    }
    let mut pixels = Vec::with_capacity(cells);
    if bps == 1 {
        pixels.extend(data.iter().map(|&b| u16::from(b)));
    } else {
        pixels.extend(data.chunks_exact(2).map(|p| match p {
            [hi, lo] => u16::from_be_bytes([*hi, *lo]),
            _ => 0,
        }));
    }
    if let Some(i) = pixels.iter().position(|&v| v > maxval) {
        let w = width as usize;
        return Err(RobotFileError::new(
            ErrorKind::Value,
            r.file,
            None,
            Some(Field::Header("pixels".to_string())),
            format!(
                "PGM pixel data: the pixel at row {}, column {} (from the top left) is {}, above \
                 maxval {maxval}",
                i / w,
                i % w,
                pixels.get(i).copied().unwrap_or(0)
            ),
        ));
    }
    Ok(pixels)
}

fn ascii_raster(
    r: &mut Reader<'_, '_>,
    width: u32,
    cells: usize,
    maxval: u16,
) -> Result<Vec<u16>, RobotFileError> {
    let mut pixels = Vec::with_capacity(cells);
    let mut count: usize = 0;
    let height = cells / (width as usize).max(1);
    loop {
        r.skip_ws_and_comments();
        let start = r.pos;
        if start >= r.b.len() {
            break;
        }
        let mut v: u32 = 0;
        while let Some(&c) = r.b.get(r.pos) {
            if !c.is_ascii_digit() {
                break;
            }
            v = (v * 10 + u32::from(c - b'0')).min(1 << 20);
            r.pos += 1;
        }
        let next = r.b.get(r.pos).copied();
        if r.pos == start || next.is_some_and(|c| !is_pnm_ws(c) && c != b'#') {
            let end = (start + 12).min(r.b.len());
            return Err(RobotFileError::new(
                ErrorKind::Syntax,
                r.file,
                Some(r.line),
                Some(Field::Header("pixels".to_string())),
                format!(
                    "PGM pixel data: expected a decimal sample, found {}",
                    show_bytes(r.b.get(start..end).unwrap_or(&[]))
                ),
            ));
        }
        if count < cells {
            if v > u32::from(maxval) {
                let w = width as usize;
                return Err(RobotFileError::new(
                    ErrorKind::Value,
                    r.file,
                    Some(r.line),
                    Some(Field::Header("pixels".to_string())),
                    format!(
                        "PGM pixel data: the pixel at row {}, column {} (from the top left) is \
                         {v}, above maxval {maxval}",
                        count / w,
                        count % w
                    ),
                ));
            }
            pixels.push(v as u16);
        }
        count = count.saturating_add(1);
    }
    if count != cells {
        return Err(RobotFileError::new(
            ErrorKind::Length,
            r.file,
            Some(r.line),
            Some(Field::Header("pixels".to_string())),
            format!("PGM pixel data: expected {cells} samples ({width} × {height}), found {count}"),
        ));
    }
    Ok(pixels)
}

/// Writes an 8-bit binary PGM (`P5`, maxval 255) of `width` × `height` samples given
/// row-major with row 0 at the top; missing samples are written as 205 (unknown grey).
/// Sizes above [`MAX_MAP_CELLS`] cannot be written: the result is then an empty `0 0`
/// image, which no reader accepts.
pub fn write_pgm8(width: u32, height: u32, pixels: &[u8]) -> Vec<u8> {
    let n = (width as usize)
        .checked_mul(height as usize)
        .filter(|&n| n <= MAX_MAP_CELLS);
    let Some(n) = n else {
        return b"P5\n0 0\n255\n".to_vec();
    };
    let header = format!("P5\n{width} {height}\n255\n");
    let mut out = Vec::with_capacity(header.len().saturating_add(n));
    out.extend_from_slice(header.as_bytes());
    out.extend((0..n).map(|i| pixels.get(i).copied().unwrap_or(205)));
    out
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use alloc::vec;

    fn err(b: &[u8]) -> RobotFileError {
        match parse_pgm(b, "map.pgm") {
            Ok(p) => panic!("expected an error, got {}x{}", p.width, p.height),
            Err(e) => e,
        }
    }

    #[test]
    fn binary_8_bit_with_comments() {
        let mut b = b"P5\n# CREATOR: test\n3 2\n# another\n255\n".to_vec();
        b.extend_from_slice(&[0, 100, 205, 254, 255, 1]);
        let p = parse_pgm(&b, "map.pgm").unwrap();
        assert_eq!((p.width(), p.height(), p.maxval()), (3, 2, 255));
        assert_eq!(p.pixels(), &[0, 100, 205, 254, 255, 1]);
        assert_eq!(p.format(), PgmFormat::Binary);
    }

    #[test]
    fn binary_16_bit_big_endian() {
        let mut b = b"P5 2 1 65535\n".to_vec();
        b.extend_from_slice(&[0x12, 0x34, 0xff, 0xff]);
        let p = parse_pgm(&b, "map.pgm").unwrap();
        assert_eq!(p.pixels(), &[0x1234, 0xffff]);
        let mut b = b"P5 1 1 1000\n".to_vec();
        b.extend_from_slice(&[0x03, 0xE9]);
        let e = err(&b);
        assert!(e.message.contains("is 1001, above maxval 1000"), "{e}");
    }

    #[test]
    fn ascii_p2() {
        let p = parse_pgm(b"P2\n2 2\n15\n0 15\n# c\n 7\t3\n", "map.pgm").unwrap();
        assert_eq!(p.pixels(), &[0, 15, 7, 3]);
        assert_eq!(p.format(), PgmFormat::Ascii);
        let e = err(b"P2\n2 2\n15\n0 15\n7\n");
        assert_eq!(e.kind, ErrorKind::Length);
        assert!(
            e.message.contains("expected 4 samples (2 × 2), found 3"),
            "{e}"
        );
        let e = err(b"P2\n2 2\n15\n0 15\n7 3 9 9\n");
        assert!(e.message.contains("found 6"), "{e}");
        let e = err(b"P2\n2 2\n15\n0 15\nx 3\n");
        assert_eq!((e.kind, e.line), (ErrorKind::Syntax, Some(5)));
        let e = err(b"P2\n2 2\n15\n0 16 1 1\n");
        assert!(e.message.contains("row 0, column 1"), "{e}");
    }

    #[test]
    fn header_errors_name_field_and_line() {
        type Case<'a> = (&'a [u8], ErrorKind, &'a str, Option<usize>, &'a str);
        let cases: &[Case] = &[
            (
                b"P6\n1 1\n255\n\0\0\0",
                ErrorKind::Syntax,
                "magic",
                Some(1),
                "colour PPM",
            ),
            (b"\x89PNG\r\n", ErrorKind::Syntax, "magic", Some(1), "PNG"),
            (b"", ErrorKind::Syntax, "magic", Some(1), "empty"),
            (
                b"P5x 1 1 255\n",
                ErrorKind::Syntax,
                "magic",
                Some(1),
                "whitespace",
            ),
            (b"P5\n", ErrorKind::Missing, "width", Some(2), "missing"),
            (b"P5\n1\n", ErrorKind::Missing, "height", Some(3), "missing"),
            (
                b"P5\n1 1\n",
                ErrorKind::Missing,
                "maxval",
                Some(3),
                "missing",
            ),
            (
                b"P5\nabc 1 255\n",
                ErrorKind::Syntax,
                "width",
                Some(2),
                "\"abc 1 255\\x0a\"",
            ),
            (
                b"P5\n1 1x 255\n",
                ErrorKind::Syntax,
                "height",
                Some(2),
                "decimal",
            ),
            (b"P5\n0 1 255\n", ErrorKind::Value, "width", Some(2), "is 0"),
            (
                b"P5\n1 0\n255\n",
                ErrorKind::Value,
                "height",
                Some(2),
                "is 0",
            ),
            (
                b"P5\n1 1\n0\n\0",
                ErrorKind::Value,
                "maxval",
                Some(3),
                "is 0",
            ),
            (
                b"P5\n1 1\n65536\n\0",
                ErrorKind::Value,
                "maxval",
                Some(3),
                "65536",
            ),
            (
                b"P5\n99999999999 1\n255\n",
                ErrorKind::Value,
                "width",
                Some(2),
                "above",
            ),
            (
                b"P5\n5000 5000\n255\n",
                ErrorKind::Limit,
                "height",
                Some(2),
                "25000000 pixels",
            ),
        ];
        for &(b, kind, field, line, needle) in cases {
            let e = err(b);
            assert_eq!((e.kind, e.field_name(), e.line), (kind, field, line), "{e}");
            assert!(e.message.contains(needle), "{e}");
            assert!(e.to_string().starts_with("map.pgm"), "{e}");
            assert!(e.message.contains(field), "{e}");
        }
    }

    #[test]
    fn data_length_mismatch_says_expected_and_found() {
        let e = err(b"P5\n3 2\n255\n\0\0\0\0\0");
        assert_eq!((e.kind, e.field_name()), (ErrorKind::Length, "pixels"));
        assert!(
            e.message
                .contains("expected 6 bytes (3 × 2 × 1 byte), found 5 (1 missing)"),
            "{e}"
        );
        let e = err(b"P5\n1 1\n300\n\0\0\0");
        assert!(
            e.message
                .contains("expected 2 bytes (1 × 1 × 2 bytes), found 3 (1 extra)"),
            "{e}"
        );
        let e = err(b"P5\n1 1\n255\r\n\0");
        assert!(e.message.contains("Windows"), "{e}");
        assert!(
            e.to_string()
                .starts_with("map.pgm line 2: PGM pixel data disagrees with the header's size"),
            "{e}"
        );
        // The size is reported against the line that declares it.
        let e = err(b"P5
# by hand
3
2
255
\0\0\0\0\0");
        assert_eq!(e.line, Some(4), "{e}");
    }

    #[test]
    fn comment_as_raster_delimiter_and_custom_limit() {
        let p = parse_pgm(b"P5 1 1 255#c\n\x07", "m").unwrap();
        assert_eq!(p.pixels(), &[7]);
        let e = parse_pgm_with_limit(b"P5 4 4 255\n", "m", 15).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Limit);
    }

    #[test]
    fn writer_round_trips() {
        let px = vec![0u8, 254, 205, 7, 8, 9];
        let b = write_pgm8(3, 2, &px);
        let p = parse_pgm(&b, "m").unwrap();
        assert_eq!(p.pixels().iter().map(|&v| v as u8).collect::<Vec<_>>(), px);
    }
}
