//! A small MCAP writer for the recording's own use (the `mcap` crate still reads every file,
//! and `whipsim recover` still rewrites damaged ones with it).
//!
//! Why not the crate's writer: it compresses each chunk as a zstd *stream* fed in small
//! writes, so zstd's match finder runs in its slower `extDict` mode and every record goes
//! through three intermediate buffers. Here a chunk's records are built in one reused buffer
//! (a message's CDR payload is encoded straight into it), the chunk is compressed in one shot
//! by a reused zstd context into a second reused buffer, and written with one call. The file
//! is the same: magic, header, data section (schemas and channels in the chunk where they are
//! first used, chunks each followed by their message indexes, metadata and attachments outside
//! chunks), data end with the data section's CRC, then the summary (schemas, channels,
//! statistics, chunk indexes, attachment and metadata indexes), the summary offsets and the
//! footer with the summary's CRC. Every chunk carries the CRC of its uncompressed records.
//!
//! A chunk reaches the file whole (one write after it is complete), so after a crash the file
//! holds every chunk but the open one. After a write error no further byte is written (the file
//! is left for `whipsim recover`); every later call returns the error.

use std::collections::BTreeMap;
use std::io::{self, Write};

// The first eight bytes of every MCAP file (and its last eight), the `mcap` crate's.
use mcap::MAGIC;

mod op {
    pub const HEADER: u8 = 0x01;
    pub const FOOTER: u8 = 0x02;
    pub const SCHEMA: u8 = 0x03;
    pub const CHANNEL: u8 = 0x04;
    pub const MESSAGE: u8 = 0x05;
    pub const CHUNK: u8 = 0x06;
    pub const MESSAGE_INDEX: u8 = 0x07;
    pub const CHUNK_INDEX: u8 = 0x08;
    pub const ATTACHMENT: u8 = 0x09;
    pub const ATTACHMENT_INDEX: u8 = 0x0A;
    pub const STATISTICS: u8 = 0x0B;
    pub const METADATA: u8 = 0x0C;
    pub const METADATA_INDEX: u8 = 0x0D;
    pub const SUMMARY_OFFSET: u8 = 0x0E;
    pub const DATA_END: u8 = 0x0F;
}

fn put_u16(b: &mut Vec<u8>, v: u16) {
    b.extend_from_slice(&v.to_le_bytes());
}
fn put_u32(b: &mut Vec<u8>, v: u32) {
    b.extend_from_slice(&v.to_le_bytes());
}
fn put_u64(b: &mut Vec<u8>, v: u64) {
    b.extend_from_slice(&v.to_le_bytes());
}
fn put_str(b: &mut Vec<u8>, s: &str) {
    put_u32(b, s.len() as u32);
    b.extend_from_slice(s.as_bytes());
}
fn put_map(b: &mut Vec<u8>, map: &BTreeMap<String, String>) {
    let bytes: usize = map.iter().map(|(k, v)| 8 + k.len() + v.len()).sum();
    put_u32(b, bytes as u32);
    for (k, v) in map {
        put_str(b, k);
        put_str(b, v);
    }
}
/// Starts a record: opcode and a length to patch with [`end_record`]; returns where it starts.
fn begin_record(b: &mut Vec<u8>, opcode: u8) -> usize {
    let at = b.len();
    b.push(opcode);
    put_u64(b, 0);
    at
}
fn end_record(b: &mut [u8], at: usize) {
    let len = (b.len() - at - 9) as u64;
    b[at + 1..at + 9].copy_from_slice(&len.to_le_bytes());
}

struct Schema {
    name: String,
    encoding: String,
    data: Vec<u8>,
}

struct ChannelRecord {
    schema_id: u16,
    topic: String,
    message_encoding: String,
    metadata: BTreeMap<String, String>,
}

/// Output with a byte count and the CRC of the data section.
struct Output<W: Write> {
    inner: W,
    position: u64,
    crc: crc32fast::Hasher,
    failed: Option<String>,
}

impl<W: Write> Output<W> {
    fn write(&mut self, bytes: &[u8], crc: bool) -> io::Result<()> {
        if let Some(e) = &self.failed {
            return Err(io::Error::other(format!("an earlier write failed: {e}")));
        }
        if let Err(e) = self.inner.write_all(bytes) {
            self.failed = Some(e.to_string());
            return Err(e);
        }
        if crc {
            self.crc.update(bytes);
        }
        self.position += bytes.len() as u64;
        Ok(())
    }
}

/// The first chunk's uncompressed size, bytes (see [`McapFile::chunk_limit`]).
const FIRST_CHUNK_BYTES: usize = 256 << 10;

/// The uncompressed size at which a file's chunk is written after `chunks_written` chunks,
/// bytes: [`FIRST_CHUNK_BYTES`] doubled once per chunk written, saturating at `largest`.
/// (`checked_shl` on the size itself is not this: it refuses only shifts of 64 bits or more
/// and lets the size's bits fall off the top, so from the 47th chunk on the limit was 0 and
/// every message became a chunk of its own: 2.7 million chunks and 559 MB of RSS for 10⁶ steps.)
fn chunk_limit_after(chunks_written: u32, largest: usize) -> usize {
    let factor = 1usize.checked_shl(chunks_written).unwrap_or(usize::MAX);
    FIRST_CHUNK_BYTES.saturating_mul(factor).min(largest)
}

/// An MCAP file being written (see the module docs). Schema and channel ids start at 1.
pub struct McapFile<W: Write> {
    out: Output<W>,
    level: i32,
    chunk_bytes: usize,
    compressor: Option<zstd::bulk::Compressor<'static>>,
    /// The open chunk's records, uncompressed.
    chunk: Vec<u8>,
    compressed: Vec<u8>,
    /// Scratch for records outside chunks.
    record: Vec<u8>,
    /// The open chunk's message time bounds, ns.
    chunk_times: Option<(u64, u64)>,
    /// Per channel id: the open chunk's message index entries (log time, offset).
    chunk_entries: Vec<Vec<(u64, u64)>>,
    /// Channel ids with entries in the open chunk, in first-use order.
    chunk_channels: Vec<u16>,
    schemas: Vec<Schema>,
    channels: Vec<ChannelRecord>,
    /// Messages per channel id (index id - 1).
    message_counts: Vec<u64>,
    times: Option<(u64, u64)>,
    chunk_indexes: Vec<u8>,
    chunk_count: u32,
    attachment_indexes: Vec<u8>,
    attachment_count: u32,
    metadata_indexes: Vec<u8>,
    metadata_count: u32,
    finished: bool,
}

impl<W: Write> McapFile<W> {
    /// Starts a file on `inner`: magic and header (`profile`, `library`); chunks of about
    /// `chunk_bytes` uncompressed bytes, zstd at `level`.
    pub fn new(
        inner: W,
        profile: &str,
        library: &str,
        level: i32,
        chunk_bytes: usize,
    ) -> io::Result<Self> {
        let mut file = Self {
            out: Output {
                inner,
                position: 0,
                crc: crc32fast::Hasher::new(),
                failed: None,
            },
            level,
            chunk_bytes,
            compressor: None,
            // allocated once at their final size (a chunk ends at its first message past
            // `chunk_bytes`): grown by doubling, each leaves its smaller copies behind in the heap
            chunk: Vec::with_capacity(chunk_bytes + chunk_bytes / 4),
            compressed: Vec::with_capacity(zstd::zstd_safe::compress_bound(
                chunk_bytes + chunk_bytes / 4,
            )),
            record: Vec::new(),
            chunk_times: None,
            chunk_entries: Vec::new(),
            chunk_channels: Vec::new(),
            schemas: Vec::new(),
            channels: Vec::new(),
            message_counts: Vec::new(),
            times: None,
            chunk_indexes: Vec::new(),
            chunk_count: 0,
            attachment_indexes: Vec::new(),
            attachment_count: 0,
            metadata_indexes: Vec::new(),
            metadata_count: 0,
            finished: false,
        };
        let mut b = Vec::with_capacity(64 + profile.len() + library.len());
        b.extend_from_slice(MAGIC);
        let at = begin_record(&mut b, op::HEADER);
        put_str(&mut b, profile);
        put_str(&mut b, library);
        end_record(&mut b, at);
        file.out.write(&b, true)?;
        Ok(file)
    }

    /// Adds a schema (the same name, encoding and data give the same id); its record goes into
    /// the open chunk.
    pub fn add_schema(&mut self, name: &str, encoding: &str, data: &[u8]) -> io::Result<u16> {
        if let Some(k) = self
            .schemas
            .iter()
            .position(|s| s.name == name && s.encoding == encoding && s.data == data)
        {
            return Ok(k as u16 + 1);
        }
        if self.schemas.len() >= usize::from(u16::MAX) {
            return Err(io::Error::other("more than 65 535 schemas"));
        }
        let schema = Schema {
            name: name.to_string(),
            encoding: encoding.to_string(),
            data: data.to_vec(),
        };
        let id = self.schemas.len() as u16 + 1;
        Self::schema_record(&mut self.chunk, id, &schema);
        self.schemas.push(schema);
        Ok(id)
    }

    /// Adds a channel; its record goes into the open chunk.
    pub fn add_channel(
        &mut self,
        schema_id: u16,
        topic: &str,
        message_encoding: &str,
        metadata: &BTreeMap<String, String>,
    ) -> io::Result<u16> {
        if self.channels.len() >= usize::from(u16::MAX) {
            return Err(io::Error::other("more than 65 535 channels"));
        }
        let channel = ChannelRecord {
            schema_id,
            topic: topic.to_string(),
            message_encoding: message_encoding.to_string(),
            metadata: metadata.clone(),
        };
        let id = self.channels.len() as u16 + 1;
        Self::channel_record(&mut self.chunk, id, &channel);
        self.channels.push(channel);
        self.message_counts.push(0);
        self.chunk_entries.push(Vec::new());
        Ok(id)
    }

    fn schema_record(b: &mut Vec<u8>, id: u16, s: &Schema) {
        let at = begin_record(b, op::SCHEMA);
        put_u16(b, id);
        put_str(b, &s.name);
        put_str(b, &s.encoding);
        put_u32(b, s.data.len() as u32);
        b.extend_from_slice(&s.data);
        end_record(b, at);
    }

    fn channel_record(b: &mut Vec<u8>, id: u16, c: &ChannelRecord) {
        let at = begin_record(b, op::CHANNEL);
        put_u16(b, id);
        put_u16(b, c.schema_id);
        put_str(b, &c.topic);
        put_str(b, &c.message_encoding);
        put_map(b, &c.metadata);
        end_record(b, at);
    }

    /// Writes a message on channel `channel_id` (from [`McapFile::add_channel`]); `payload`
    /// appends its data to the buffer it is given. The chunk is written once it is full.
    pub fn write_message(
        &mut self,
        channel_id: u16,
        sequence: u32,
        log_time: u64,
        payload: impl FnOnce(&mut Vec<u8>),
    ) -> io::Result<()> {
        let k = usize::from(channel_id).wrapping_sub(1);
        if k >= self.channels.len() {
            return Err(io::Error::other(format!("unknown channel id {channel_id}")));
        }
        if let Some(e) = &self.out.failed {
            return Err(io::Error::other(format!("an earlier write failed: {e}")));
        }
        let b = &mut self.chunk;
        let at = begin_record(b, op::MESSAGE);
        put_u16(b, channel_id);
        put_u32(b, sequence);
        put_u64(b, log_time);
        put_u64(b, log_time);
        payload(b);
        end_record(b, at);
        if self.chunk_entries[k].is_empty() {
            self.chunk_channels.push(channel_id);
        }
        self.chunk_entries[k].push((log_time, at as u64));
        self.message_counts[k] += 1;
        self.chunk_times = Some(match self.chunk_times {
            None => (log_time, log_time),
            Some((a, z)) => (a.min(log_time), z.max(log_time)),
        });
        if self.chunk.len() >= self.chunk_limit() {
            self.finish_chunk()?;
        }
        Ok(())
    }

    /// Uncompressed size at which the open chunk is written: the first chunk at most
    /// [`FIRST_CHUNK_BYTES`], each next one twice the last, up to `chunk_bytes`. A crash loses
    /// the open chunk, so a run that dies early (a nearly full disk, `kill -9` in its first
    /// seconds) still leaves whole chunks on disk; a long run makes four more chunks.
    fn chunk_limit(&self) -> usize {
        chunk_limit_after(self.chunk_count, self.chunk_bytes)
    }

    /// Compresses and writes the open chunk and its message indexes.
    fn finish_chunk(&mut self) -> io::Result<()> {
        if self.chunk.is_empty() {
            return Ok(());
        }
        let (start, end) = self.chunk_times.unwrap_or((0, 0));
        let uncompressed_crc = crc32fast::hash(&self.chunk);
        let compressor = match &mut self.compressor {
            Some(c) => c,
            None => self
                .compressor
                .insert(zstd::bulk::Compressor::new(self.level)?),
        };
        let body = &mut self.compressed;
        body.clear();
        body.reserve(zstd::zstd_safe::compress_bound(self.chunk.len()));
        compressor.compress_to_buffer(&self.chunk[..], body)?;
        let compressed_size = body.len() as u64;
        // the chunk record's header; the compressed records follow it
        let h = &mut self.record;
        h.clear();
        h.push(op::CHUNK);
        let compression = "zstd";
        let body_len = 8 + 8 + 8 + 4 + 4 + compression.len() as u64 + 8 + compressed_size;
        put_u64(h, body_len);
        put_u64(h, start);
        put_u64(h, end);
        put_u64(h, self.chunk.len() as u64);
        put_u32(h, uncompressed_crc);
        put_str(h, compression);
        put_u64(h, compressed_size);
        let chunk_start = self.out.position;
        let chunk_length = 9 + body_len;
        self.out.write(&self.record, true)?;
        self.out.write(&self.compressed, true)?;
        // message indexes, in channel id order
        self.chunk_channels.sort_unstable();
        let r = &mut self.record;
        r.clear();
        let mut offsets = Vec::with_capacity(self.chunk_channels.len());
        for &id in &self.chunk_channels {
            let entries = &mut self.chunk_entries[usize::from(id) - 1];
            offsets.push((id, chunk_start + chunk_length + r.len() as u64));
            let at = begin_record(r, op::MESSAGE_INDEX);
            put_u16(r, id);
            put_u32(r, (16 * entries.len()) as u32);
            for &(t, o) in entries.iter() {
                put_u64(r, t);
                put_u64(r, o);
            }
            end_record(r, at);
            entries.clear();
        }
        let index_length = r.len() as u64;
        self.out.write(&self.record, true)?;
        // the chunk index, for the summary
        let x = &mut self.chunk_indexes;
        let at = begin_record(x, op::CHUNK_INDEX);
        put_u64(x, start);
        put_u64(x, end);
        put_u64(x, chunk_start);
        put_u64(x, chunk_length);
        put_u32(x, (10 * offsets.len()) as u32);
        for (id, o) in offsets {
            put_u16(x, id);
            put_u64(x, o);
        }
        put_u64(x, index_length);
        put_str(x, "zstd");
        put_u64(x, compressed_size);
        put_u64(x, self.chunk.len() as u64);
        end_record(x, at);
        self.chunk_count += 1;
        self.times = Some(match self.times {
            None => (start, end),
            Some((a, z)) => (a.min(start), z.max(end)),
        });
        self.chunk.clear();
        self.chunk_channels.clear();
        self.chunk_times = None;
        Ok(())
    }

    /// Writes a metadata record (outside chunks: the open chunk is written first).
    pub fn write_metadata(
        &mut self,
        name: &str,
        entries: &BTreeMap<String, String>,
    ) -> io::Result<()> {
        self.finish_chunk()?;
        let r = &mut self.record;
        r.clear();
        let at = begin_record(r, op::METADATA);
        put_str(r, name);
        put_map(r, entries);
        end_record(r, at);
        let offset = self.out.position;
        let length = self.record.len() as u64;
        self.out.write(&self.record, true)?;
        let x = &mut self.metadata_indexes;
        let at = begin_record(x, op::METADATA_INDEX);
        put_u64(x, offset);
        put_u64(x, length);
        put_str(x, name);
        end_record(x, at);
        self.metadata_count += 1;
        Ok(())
    }

    /// Writes an attachment (outside chunks: the open chunk is written first), with its CRC.
    pub fn attach(
        &mut self,
        log_time: u64,
        create_time: u64,
        name: &str,
        media_type: &str,
        data: &[u8],
    ) -> io::Result<()> {
        self.finish_chunk()?;
        let r = &mut self.record;
        r.clear();
        let at = begin_record(r, op::ATTACHMENT);
        put_u64(r, log_time);
        put_u64(r, create_time);
        put_str(r, name);
        put_str(r, media_type);
        put_u64(r, data.len() as u64);
        r.extend_from_slice(data);
        let crc = crc32fast::hash(&r[at + 9..]);
        put_u32(r, crc);
        end_record(r, at);
        let offset = self.out.position;
        let length = self.record.len() as u64;
        self.out.write(&self.record, true)?;
        let x = &mut self.attachment_indexes;
        let at = begin_record(x, op::ATTACHMENT_INDEX);
        put_u64(x, offset);
        put_u64(x, length);
        put_u64(x, log_time);
        put_u64(x, create_time);
        put_u64(x, data.len() as u64);
        put_str(x, name);
        put_str(x, media_type);
        end_record(x, at);
        self.attachment_count += 1;
        Ok(())
    }

    /// Writes the open chunk, the data end, the summary, the summary offsets, the footer and
    /// the closing magic, and flushes. Idempotent; after a write error it writes nothing and
    /// returns that error.
    pub fn finish(&mut self) -> io::Result<()> {
        if self.finished {
            return Ok(());
        }
        self.finish_chunk()?;
        let mut b = Vec::with_capacity(16);
        let at = begin_record(&mut b, op::DATA_END);
        put_u32(&mut b, self.out.crc.clone().finalize());
        end_record(&mut b, at);
        self.out.write(&b, false)?;

        // the summary: its groups, each one kind of record, and their offsets
        let summary_start = self.out.position;
        let mut s = Vec::new();
        let mut groups: Vec<(u8, u64, u64)> = Vec::new();
        let mut group = |s: &mut Vec<u8>, opcode: u8, fill: &mut dyn FnMut(&mut Vec<u8>)| {
            let from = s.len();
            fill(s);
            if s.len() > from {
                groups.push((opcode, summary_start + from as u64, (s.len() - from) as u64));
            }
        };
        group(&mut s, op::SCHEMA, &mut |s| {
            for (k, schema) in self.schemas.iter().enumerate() {
                Self::schema_record(s, k as u16 + 1, schema);
            }
        });
        group(&mut s, op::CHANNEL, &mut |s| {
            for (k, channel) in self.channels.iter().enumerate() {
                Self::channel_record(s, k as u16 + 1, channel);
            }
        });
        let (first, last) = self.times.unwrap_or((0, 0));
        let counts: Vec<(u16, u64)> = self
            .message_counts
            .iter()
            .enumerate()
            .filter(|(_, &n)| n > 0)
            .map(|(k, &n)| (k as u16 + 1, n))
            .collect();
        group(&mut s, op::STATISTICS, &mut |s| {
            let at = begin_record(s, op::STATISTICS);
            put_u64(s, counts.iter().map(|c| c.1).sum());
            put_u16(s, self.schemas.len() as u16);
            put_u32(s, self.channels.len() as u32);
            put_u32(s, self.attachment_count);
            put_u32(s, self.metadata_count);
            put_u32(s, self.chunk_count);
            put_u64(s, first);
            put_u64(s, last);
            put_u32(s, (10 * counts.len()) as u32);
            for &(id, n) in &counts {
                put_u16(s, id);
                put_u64(s, n);
            }
            end_record(s, at);
        });
        group(&mut s, op::CHUNK_INDEX, &mut |s| {
            s.extend_from_slice(&self.chunk_indexes)
        });
        group(&mut s, op::ATTACHMENT_INDEX, &mut |s| {
            s.extend_from_slice(&self.attachment_indexes)
        });
        group(&mut s, op::METADATA_INDEX, &mut |s| {
            s.extend_from_slice(&self.metadata_indexes)
        });
        let summary_offset_start = summary_start + s.len() as u64;
        for (opcode, start, length) in groups {
            let at = begin_record(&mut s, op::SUMMARY_OFFSET);
            s.push(opcode);
            put_u64(&mut s, start);
            put_u64(&mut s, length);
            end_record(&mut s, at);
        }
        // the footer; the summary CRC covers everything from the summary's start to the
        // footer's summary_offset_start field
        s.push(op::FOOTER);
        put_u64(&mut s, 8 + 8 + 4);
        put_u64(&mut s, summary_start);
        put_u64(&mut s, summary_offset_start);
        let crc = crc32fast::hash(&s);
        put_u32(&mut s, crc);
        s.extend_from_slice(MAGIC);
        self.out.write(&s, false)?;
        self.out.inner.flush()?;
        self.finished = true;
        Ok(())
    }

    /// The output (after [`McapFile::finish`]).
    pub fn into_inner(self) -> W {
        self.out.inner
    }
}

#[cfg(test)]
#[path = "mcap_file_tests.rs"]
mod tests;
