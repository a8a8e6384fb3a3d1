//! A small, bounds-checked CDR (XCDR1, the ROS 2 default) reader and writer for the five
//! message types a grade needs.
//!
//! Written here rather than taken from the `cdr` crate: its `read_vec` allocates a
//! string's or sequence's stated length before checking it against the message, so one
//! corrupt length in a bag would allocate up to 4 GiB. Here every length is checked
//! against the bytes left before anything is allocated, and every error names the field.
//!
//! Layout: a 4-byte encapsulation header (`00 01` little-endian, `00 00` big-endian, two
//! option bytes), then the fields in declaration order, each primitive aligned to its own
//! size (at most 8) counted from the end of the header; a string is a `u32` length that
//! counts its terminating NUL, the bytes, the NUL; a sequence is a `u32` count, then the
//! elements.

/// A CDR decoding fault: the field (dotted path) and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CdrError {
    /// The field being read (`ranges`, `transforms[2].child_frame_id`).
    pub field: String,
    /// What is wrong.
    pub message: String,
}

/// A reader over one serialized message.
#[derive(Debug)]
pub struct CdrReader<'a> {
    body: &'a [u8],
    pos: usize,
    little: bool,
}

impl<'a> CdrReader<'a> {
    /// Checks the encapsulation header and starts after it.
    pub fn new(data: &'a [u8]) -> Result<CdrReader<'a>, CdrError> {
        if data.len() < 4 {
            return Err(CdrError {
                field: "encapsulation".to_string(),
                message: format!(
                    "the message has {} bytes, fewer than the 4 of a CDR header",
                    data.len()
                ),
            });
        }
        let little = match (data[0], data[1]) {
            (0, 1) => true,
            (0, 0) => false,
            (a, b) => {
                return Err(CdrError {
                    field: "encapsulation".to_string(),
                    message: format!("header {a:02x} {b:02x} is not plain CDR (00 00 or 00 01)"),
                })
            }
        };
        Ok(CdrReader {
            body: &data[4..],
            pos: 0,
            little,
        })
    }

    fn err(&self, field: &str, message: String) -> CdrError {
        CdrError {
            field: field.to_string(),
            message,
        }
    }

    fn take<const N: usize>(&mut self, field: &str) -> Result<[u8; N], CdrError> {
        let start = self.pos.div_ceil(N) * N;
        let end = start + N;
        let Some(bytes) = self.body.get(start..end) else {
            return Err(self.err(
                field,
                format!(
                    "the message ends at byte {} of its body; this {N}-byte field needs bytes {start}..{end}",
                    self.body.len()
                ),
            ));
        };
        let mut out = [0u8; N];
        out.copy_from_slice(bytes);
        if self.little != cfg!(target_endian = "little") {
            out.reverse();
        }
        self.pos = end;
        Ok(out)
    }

    /// A `uint8` / `int8`.
    pub fn u8(&mut self, field: &str) -> Result<u8, CdrError> {
        Ok(self.take::<1>(field)?[0])
    }

    /// A `uint32`.
    pub fn u32(&mut self, field: &str) -> Result<u32, CdrError> {
        Ok(u32::from_ne_bytes(self.take(field)?))
    }

    /// An `int32`.
    pub fn i32(&mut self, field: &str) -> Result<i32, CdrError> {
        Ok(i32::from_ne_bytes(self.take(field)?))
    }

    /// A `float32`.
    pub fn f32(&mut self, field: &str) -> Result<f32, CdrError> {
        Ok(f32::from_ne_bytes(self.take(field)?))
    }

    /// A `float64`.
    pub fn f64(&mut self, field: &str) -> Result<f64, CdrError> {
        Ok(f64::from_ne_bytes(self.take(field)?))
    }

    fn count(&mut self, field: &str, element_bytes: usize) -> Result<usize, CdrError> {
        let n = self.u32(field)? as usize;
        let align = element_bytes.clamp(1, 8);
        let start = if n == 0 {
            self.pos
        } else {
            self.pos.div_ceil(align) * align
        };
        let left = self.body.len().saturating_sub(start);
        if n.checked_mul(element_bytes).is_none_or(|b| b > left) {
            return Err(self.err(
                field,
                format!(
                    "the length says {n} elements of {element_bytes} bytes, but only {left} bytes are left in the message"
                ),
            ));
        }
        Ok(n)
    }

    /// A `string` (UTF-8, NUL-terminated).
    pub fn string(&mut self, field: &str) -> Result<String, CdrError> {
        let n = self.count(field, 1)?;
        let bytes = &self.body[self.pos..self.pos + n];
        self.pos += n;
        let text = match bytes.split_last() {
            Some((0, text)) => text,
            None => &[][..],
            Some(_) => {
                return Err(self.err(field, "the string does not end in a NUL byte".to_string()))
            }
        };
        String::from_utf8(text.to_vec())
            .map_err(|_| self.err(field, "the string is not UTF-8".to_string()))
    }

    /// A `float32[]`.
    pub fn f32_seq(&mut self, field: &str) -> Result<Vec<f32>, CdrError> {
        let n = self.count(field, 4)?;
        (0..n).map(|_| self.f32(field)).collect()
    }

    /// An `int8[]`.
    pub fn i8_seq(&mut self, field: &str) -> Result<Vec<i8>, CdrError> {
        let n = self.count(field, 1)?;
        let bytes = &self.body[self.pos..self.pos + n];
        self.pos += n;
        Ok(bytes.iter().map(|&b| b as i8).collect())
    }

    /// A sequence's element count, checked against the bytes left at `min_element_bytes`
    /// each (for sequences of structures).
    pub fn seq_len(&mut self, field: &str, min_element_bytes: usize) -> Result<usize, CdrError> {
        self.count(field, min_element_bytes.max(1))
    }
}

/// A little-endian CDR writer: the tests' bags, and the fixture generator's mirror.
#[derive(Debug, Default)]
pub struct CdrWriter {
    body: Vec<u8>,
}

impl CdrWriter {
    /// An empty message.
    pub fn new() -> CdrWriter {
        CdrWriter::default()
    }

    fn put(&mut self, bytes: &[u8]) {
        let n = bytes.len();
        while self.body.len() % n != 0 {
            self.body.push(0);
        }
        self.body.extend_from_slice(bytes);
    }

    /// A `uint8`.
    pub fn u8(&mut self, v: u8) {
        self.put(&[v]);
    }

    /// A `uint32`.
    pub fn u32(&mut self, v: u32) {
        self.put(&v.to_le_bytes());
    }

    /// An `int32`.
    pub fn i32(&mut self, v: i32) {
        self.put(&v.to_le_bytes());
    }

    /// A `float32`.
    pub fn f32(&mut self, v: f32) {
        self.put(&v.to_le_bytes());
    }

    /// A `float64`.
    pub fn f64(&mut self, v: f64) {
        self.put(&v.to_le_bytes());
    }

    /// A `string`.
    pub fn string(&mut self, s: &str) {
        self.u32(s.len() as u32 + 1);
        self.body.extend_from_slice(s.as_bytes());
        self.body.push(0);
    }

    /// A `float32[]`.
    pub fn f32_seq(&mut self, v: &[f32]) {
        self.u32(v.len() as u32);
        for &x in v {
            self.f32(x);
        }
    }

    /// An `int8[]`.
    pub fn i8_seq(&mut self, v: &[i8]) {
        self.u32(v.len() as u32);
        self.body.extend(v.iter().map(|&b| b as u8));
    }

    /// The serialized message, with its little-endian encapsulation header.
    pub fn finish(self) -> Vec<u8> {
        let mut out = vec![0, 1, 0, 0];
        out.extend(self.body);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_written_message_reads_back_aligned() {
        let mut w = CdrWriter::new();
        w.u8(7);
        w.f64(1.5);
        w.string("base_scan");
        w.f32_seq(&[1.0, f32::INFINITY]);
        let bytes = w.finish();
        // u8 at 0, f64 aligned to 8, the string's length at 16.
        assert_eq!(bytes.len(), 4 + 16 + 4 + 10 + 2 + 4 + 8);
        let mut r = CdrReader::new(&bytes).unwrap();
        assert_eq!(r.u8("a").unwrap(), 7);
        assert_eq!(r.f64("b").unwrap(), 1.5);
        assert_eq!(r.string("c").unwrap(), "base_scan");
        assert_eq!(r.f32_seq("d").unwrap(), vec![1.0, f32::INFINITY]);
        assert!(r.u8("e").is_err());
    }

    #[test]
    fn big_endian_messages_are_read_too() {
        let mut bytes = vec![0, 0, 0, 0];
        bytes.extend_from_slice(&7u32.to_be_bytes());
        bytes.extend_from_slice(&[0; 4]); // padding to 8
        bytes.extend_from_slice(&2.5f64.to_be_bytes());
        bytes.extend_from_slice(&3u32.to_be_bytes());
        bytes.extend_from_slice(b"ab\0");
        let mut r = CdrReader::new(&bytes).unwrap();
        assert_eq!(r.u32("a").unwrap(), 7);
        assert_eq!(r.f64("b").unwrap(), 2.5);
        assert_eq!(r.string("c").unwrap(), "ab");
    }

    #[test]
    fn a_length_past_the_end_is_refused_before_allocating() {
        let mut w = CdrWriter::new();
        w.u32(u32::MAX);
        let bytes = w.finish();
        let e = CdrReader::new(&bytes)
            .unwrap()
            .f32_seq("ranges")
            .unwrap_err();
        assert_eq!(e.field, "ranges");
        assert!(e.message.contains("4294967295 elements"), "{}", e.message);
        let e = CdrReader::new(&[0, 9, 0, 0]).unwrap_err();
        assert_eq!(e.field, "encapsulation");
    }
}
