//! Unit tests of `mcap_file` (a file of their own to keep the module short).
use super::*;

/// A file of two channels over several chunks, with metadata and an attachment.
fn sample() -> Vec<u8> {
    let mut f = McapFile::new(Vec::new(), "ros2", "test", -5, 1000).unwrap();
    let mut meta = BTreeMap::new();
    meta.insert("key".to_string(), "value".to_string());
    f.write_metadata("first", &meta).unwrap();
    f.attach(1, 2, "config.toml", "application/toml", b"a = 1\n")
        .unwrap();
    let schema = f
        .add_schema("pkg/msg/A", "ros2msg", b"float64 x\n")
        .unwrap();
    assert_eq!(
        f.add_schema("pkg/msg/A", "ros2msg", b"float64 x\n")
            .unwrap(),
        schema
    );
    let a = f.add_channel(schema, "/a", "cdr", &meta).unwrap();
    let b = f
        .add_channel(schema, "/b", "cdr", &BTreeMap::new())
        .unwrap();
    for step in 0..200u32 {
        let x = f64::from(step).sin();
        f.write_message(a, step, u64::from(step) * 10, |buf| {
            buf.extend_from_slice(&[0, 1, 0, 0]);
            buf.extend_from_slice(&x.to_le_bytes());
        })
        .unwrap();
        if step % 3 == 0 {
            f.write_message(b, step, u64::from(step) * 10 + 5, |buf| {
                buf.extend_from_slice(&[0, 1, 0, 0, 7])
            })
            .unwrap();
        }
    }
    f.write_metadata("last", &BTreeMap::new()).unwrap();
    f.finish().unwrap();
    f.into_inner()
}

/// The uncompressed sizes of the chunks of a file of `messages` messages of 4100 bytes (a
/// record of 4131 bytes each) written with chunks of up to `chunk_bytes`.
fn chunk_sizes(chunk_bytes: usize, messages: u32) -> Vec<u64> {
    let mut f = McapFile::new(Vec::new(), "ros2", "test", -5, chunk_bytes).unwrap();
    let schema = f
        .add_schema("pkg/msg/A", "ros2msg", b"float64[512] x\n")
        .unwrap();
    let a = f
        .add_channel(schema, "/a", "cdr", &BTreeMap::new())
        .unwrap();
    let payload = vec![7u8; MESSAGE_BYTES];
    for step in 0..messages {
        f.write_message(a, step, u64::from(step), |buf| {
            buf.extend_from_slice(&payload)
        })
        .unwrap();
    }
    f.finish().unwrap();
    let bytes = f.into_inner();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    summary
        .chunk_indexes
        .iter()
        .map(|c| c.uncompressed_size)
        .collect()
}

/// The payload of each message of [`chunk_sizes`], bytes.
const MESSAGE_BYTES: usize = 4100;

/// Chunks start small and double up to the configured size, so a run that dies early
/// still leaves whole chunks on disk.
#[test]
fn chunks_grow_from_the_first_size_to_the_configured_one() {
    let sizes = chunk_sizes(1 << 20, 1200);
    // a message record is its payload plus 31 bytes: a chunk closes on the message that
    // reaches its limit
    let record = MESSAGE_BYTES as u64 + 31;
    let limits = [256 << 10, 512 << 10, 1 << 20, 1 << 20];
    for (k, (&size, &limit)) in sizes.iter().zip(&limits).enumerate() {
        assert!(
            size >= limit && size < limit + record + 200,
            "chunk {k}: {size} bytes for a limit of {limit}: {sizes:?}"
        );
    }
    assert!(sizes.len() > limits.len(), "{sizes:?}");
}

/// The limit never falls as chunks are written, however many: it once did, from the 47th
/// chunk on (the first size shifted past 64 bits became 0), and a 10⁶-step run wrote every
/// message as a chunk of its own.
#[test]
fn the_chunk_limit_stays_at_the_configured_size_for_any_number_of_chunks() {
    let largest = 4 << 20;
    let mut last = 0;
    for chunks in (0..=300).chain([u32::MAX - 1, u32::MAX]) {
        let limit = chunk_limit_after(chunks, largest);
        assert!(limit >= last, "after {chunks} chunks: {limit} < {last}");
        assert!(limit <= largest, "after {chunks} chunks: {limit}");
        last = limit;
    }
    assert_eq!(chunk_limit_after(0, largest), 256 << 10);
    assert_eq!(chunk_limit_after(4, largest), largest);
    assert_eq!(chunk_limit_after(300, largest), largest);
    assert_eq!(chunk_limit_after(300, usize::MAX), usize::MAX);
}

/// A long file: 80 chunks, each of them at the configured size (the file-level check of the
/// test above).
#[test]
fn a_file_of_many_chunks_keeps_every_chunk_at_the_configured_size() {
    let chunk_bytes = 256 << 10;
    let per_chunk = chunk_bytes / (MESSAGE_BYTES + 31) + 1;
    let sizes = chunk_sizes(chunk_bytes, 80 * per_chunk as u32);
    assert_eq!(sizes.len(), 80);
    for (k, &size) in sizes.iter().enumerate() {
        assert!(size >= chunk_bytes as u64, "chunk {k}: {size} bytes");
    }
}

#[test]
fn the_mcap_crate_reads_every_message_summary_and_index_back() {
    let bytes = sample();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let stats = summary.stats.as_ref().unwrap();
    assert_eq!(stats.message_count, 200 + 67);
    assert_eq!((stats.schema_count, stats.channel_count), (1, 2));
    assert_eq!((stats.attachment_count, stats.metadata_count), (1, 2));
    assert_eq!(stats.chunk_count as usize, summary.chunk_indexes.len());
    assert!(summary.chunk_indexes.len() > 3, "small chunks: several");
    assert_eq!(
        (stats.message_start_time, stats.message_end_time),
        (0, 1990)
    );
    assert_eq!(summary.channels[&1].topic, "/a");
    assert_eq!(summary.channels[&1].metadata["key"], "value");
    assert_eq!(summary.metadata_indexes.len(), 2);
    assert_eq!(summary.attachment_indexes[0].name, "config.toml");
    // the messages, in order, with their payloads
    let messages: Vec<_> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| m.unwrap())
        .collect();
    assert_eq!(messages.len(), 267);
    let on_a: Vec<_> = messages
        .iter()
        .filter(|m| m.channel.topic == "/a")
        .collect();
    for (step, m) in on_a.iter().enumerate() {
        assert_eq!(m.sequence as usize, step);
        assert_eq!(m.log_time, step as u64 * 10);
        assert_eq!(m.publish_time, m.log_time);
        let x = f64::from_le_bytes(m.data[4..12].try_into().unwrap());
        assert_eq!(x, (step as f64).sin());
    }
    // each chunk's message indexes point at its messages
    let mut indexed = 0;
    for index in &summary.chunk_indexes {
        let entries = summary.read_message_indexes(&bytes, index).unwrap();
        for (channel, entries) in entries {
            for e in entries {
                let m = summary.seek_message(&bytes, index, &e).unwrap();
                assert_eq!(m.channel.id, channel.id);
                assert_eq!(m.log_time, e.log_time);
                indexed += 1;
            }
        }
    }
    assert_eq!(indexed, 267);
}

#[test]
fn a_damaged_chunk_fails_its_crc() {
    let mut bytes = sample();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let chunk = &summary.chunk_indexes[1];
    // a byte of the compressed records (after the chunk's header)
    let at = (chunk.chunk_start_offset + chunk.chunk_length - 2) as usize;
    bytes[at] ^= 0x55;
    let read: Result<Vec<_>, _> = mcap::MessageStream::new(&bytes).unwrap().collect();
    assert!(read.is_err());
}
