//! A small ROS 2 CDR (XCDR1, little-endian) writer and reader: the primitives, strings and
//! sequences, and `std_msgs/msg/String` (the record of how a run ended). The project's own
//! messages, flat runs of primitives, are encoded by [`super::message::Layout`].
//!
//! The wire format: a 4-byte encapsulation header `00 01 00 00` (CDR, little-endian), then the
//! fields in declaration order, each primitive aligned to its own size (at most 8) relative to
//! the first byte after the header; strings are a `u32` length that counts the terminating NUL,
//! the bytes and the NUL; sequences a `u32` element count and the elements (no padding for an
//! empty sequence, as the ROS 2 and the Python `mcap-ros2-support` readers expect). No ROS
//! installation is needed to write or read these messages.

/// The encapsulation header of a little-endian plain-CDR payload.
pub const CDR_LE_HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// An error decoding a CDR payload.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CdrError {
    /// The payload ended before the field.
    #[error("CDR payload truncated while reading {field} at byte {offset}")]
    Truncated {
        /// The field being read.
        field: &'static str,
        /// Byte offset in the payload.
        offset: usize,
    },
    /// The encapsulation header is not little-endian plain CDR.
    #[error("unsupported CDR encapsulation header {0:02x?} (expected 00 01 00 00)")]
    Encapsulation([u8; 4]),
    /// A string is not NUL-terminated UTF-8.
    #[error("invalid CDR string at byte {0}")]
    InvalidString(usize),
}

/// Writes CDR little-endian payloads, encapsulation header included.
#[derive(Debug, Clone)]
pub struct CdrWriter {
    buffer: Vec<u8>,
}

impl Default for CdrWriter {
    fn default() -> Self {
        Self::new()
    }
}

impl CdrWriter {
    /// An empty payload (just the encapsulation header).
    pub fn new() -> Self {
        Self::with_capacity(64)
    }

    /// An empty payload with room for `capacity` bytes.
    pub fn with_capacity(capacity: usize) -> Self {
        let mut buffer = Vec::with_capacity(capacity.max(4));
        buffer.extend_from_slice(&CDR_LE_HEADER);
        Self { buffer }
    }

    /// An empty payload written into `buffer` (cleared; its allocation is reused).
    pub fn from_buffer(mut buffer: Vec<u8>) -> Self {
        buffer.clear();
        buffer.extend_from_slice(&CDR_LE_HEADER);
        Self { buffer }
    }

    /// Bytes written after the encapsulation header (the alignment origin).
    pub fn position(&self) -> usize {
        self.buffer.len() - CDR_LE_HEADER.len()
    }

    fn align(&mut self, alignment: usize) {
        let rest = self.position() % alignment;
        if rest != 0 {
            self.buffer.resize(self.buffer.len() + alignment - rest, 0);
        }
    }

    /// A `uint32`.
    pub fn u32(&mut self, value: u32) {
        self.align(4);
        self.buffer.extend_from_slice(&value.to_le_bytes());
    }

    /// An `int32`.
    pub fn i32(&mut self, value: i32) {
        self.align(4);
        self.buffer.extend_from_slice(&value.to_le_bytes());
    }

    /// A `float64`.
    pub fn f64(&mut self, value: f64) {
        self.align(8);
        self.buffer.extend_from_slice(&value.to_le_bytes());
    }

    /// A `string`.
    pub fn string(&mut self, value: &str) {
        self.u32(value.len() as u32 + 1);
        self.buffer.extend_from_slice(value.as_bytes());
        self.buffer.push(0);
    }

    /// A `string[]`.
    pub fn string_sequence<S: AsRef<str>>(&mut self, values: &[S]) {
        self.u32(values.len() as u32);
        for value in values {
            self.string(value.as_ref());
        }
    }

    /// A `float64[]`.
    pub fn f64_sequence(&mut self, values: &[f64]) {
        self.u32(values.len() as u32);
        if values.is_empty() {
            return;
        }
        self.align(8);
        let start = self.buffer.len();
        self.buffer.resize(start + values.len() * 8, 0);
        for (bytes, value) in self.buffer[start..].chunks_exact_mut(8).zip(values) {
            bytes.copy_from_slice(&value.to_le_bytes());
        }
    }

    /// Appends bytes that were encoded at the same alignment position (see
    /// [`CdrWriter::position`]); used to reuse an encoded name list.
    pub fn raw(&mut self, bytes: &[u8]) {
        self.buffer.extend_from_slice(bytes);
    }

    /// The payload.
    pub fn finish(self) -> Vec<u8> {
        self.buffer
    }
}

/// Reads CDR little-endian payloads.
#[derive(Debug, Clone)]
pub struct CdrReader<'a> {
    data: &'a [u8],
    offset: usize,
}

impl<'a> CdrReader<'a> {
    /// Checks the encapsulation header and positions after it.
    pub fn new(payload: &'a [u8]) -> Result<Self, CdrError> {
        let header: [u8; 4] =
            payload
                .get(..4)
                .and_then(|h| h.try_into().ok())
                .ok_or(CdrError::Truncated {
                    field: "encapsulation header",
                    offset: 0,
                })?;
        if header != CDR_LE_HEADER {
            return Err(CdrError::Encapsulation(header));
        }
        Ok(Self {
            data: &payload[4..],
            offset: 0,
        })
    }

    fn align(&mut self, alignment: usize) {
        let rest = self.offset % alignment;
        if rest != 0 {
            self.offset += alignment - rest;
        }
    }

    fn take(&mut self, n: usize, field: &'static str) -> Result<&'a [u8], CdrError> {
        let end = self.offset.checked_add(n).filter(|&e| e <= self.data.len());
        match end {
            Some(end) => {
                let bytes = &self.data[self.offset..end];
                self.offset = end;
                Ok(bytes)
            }
            None => Err(CdrError::Truncated {
                field,
                offset: self.offset + 4,
            }),
        }
    }

    /// A `uint32`.
    pub fn u32(&mut self, field: &'static str) -> Result<u32, CdrError> {
        self.align(4);
        let b = self.take(4, field)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }

    /// An `int32`.
    pub fn i32(&mut self, field: &'static str) -> Result<i32, CdrError> {
        self.align(4);
        let b = self.take(4, field)?;
        Ok(i32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }

    /// A `float64`.
    pub fn f64(&mut self, field: &'static str) -> Result<f64, CdrError> {
        self.align(8);
        let b = self.take(8, field)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Ok(f64::from_le_bytes(a))
    }

    /// A `string`.
    pub fn string(&mut self, field: &'static str) -> Result<String, CdrError> {
        let length = self.u32(field)? as usize;
        let start = self.offset + 4;
        let bytes = self.take(length, field)?;
        match bytes.split_last() {
            Some((0, text)) => std::str::from_utf8(text)
                .map(str::to_string)
                .map_err(|_| CdrError::InvalidString(start)),
            None => Ok(String::new()),
            Some(_) => Err(CdrError::InvalidString(start)),
        }
    }

    /// A `string[]`.
    pub fn string_sequence(&mut self, field: &'static str) -> Result<Vec<String>, CdrError> {
        let count = self.u32(field)? as usize;
        // each string takes at least 5 bytes: refuse counts the payload cannot hold
        if count > self.data.len() {
            return Err(CdrError::Truncated {
                field,
                offset: self.offset + 4,
            });
        }
        (0..count).map(|_| self.string(field)).collect()
    }

    /// A `float64[]`.
    pub fn f64_sequence(&mut self, field: &'static str) -> Result<Vec<f64>, CdrError> {
        let count = self.u32(field)? as usize;
        if count == 0 {
            return Ok(Vec::new());
        }
        self.align(8);
        let bytes = self.take(count.saturating_mul(8), field)?;
        Ok(bytes
            .chunks_exact(8)
            .map(|c| {
                let mut a = [0u8; 8];
                a.copy_from_slice(c);
                f64::from_le_bytes(a)
            })
            .collect())
    }
}

/// Encodes `std_msgs/msg/String`.
pub fn encode_string(text: &str) -> Vec<u8> {
    let mut w = CdrWriter::with_capacity(text.len() + 16);
    w.string(text);
    w.finish()
}

/// Decodes `std_msgs/msg/String`.
pub fn decode_string(payload: &[u8]) -> Result<String, CdrError> {
    CdrReader::new(payload)?.string("data")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strings_round_trip_and_truncation_is_refused() {
        let bytes = encode_string("héllo");
        assert_eq!(decode_string(&bytes).unwrap(), "héllo");
        for cut in 0..bytes.len() {
            assert!(decode_string(&bytes[..cut]).is_err(), "cut {cut}");
        }
        let mut w = CdrWriter::new();
        w.u32(3);
        w.f64(0.5);
        w.f64_sequence(&[1.0, -2.0]);
        let bytes = w.finish();
        let mut r = CdrReader::new(&bytes).unwrap();
        assert_eq!(r.u32("a").unwrap(), 3);
        assert_eq!(r.f64("b").unwrap(), 0.5);
        assert_eq!(r.f64_sequence("c").unwrap(), [1.0, -2.0]);
    }
}
