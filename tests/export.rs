//! `whipsim export`: a short real bubble case (the main job's `all` case, shortened) recorded
//! at level `steps`, exported as Parquet and CSV (the library call behind `whipsim export`);
//! the Parquet file is read back with the parquet crate's reader, the CSV by parsing, and both
//! are checked against the values decoded from the MCAP file: one row per recorded step,
//! columns bit-identical.

mod main_job;
use arrow_array::{Array, Float64Array, Int64Array, RecordBatch};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use whipsim::recording::export::{export, export_in_batches, ExportFormat};
use whipsim::recording::replay::{read_metadata, RecordedPlan, RunMetadata};
use whipsim::recording::{Rate, RecordingLevel};

const STEPS: usize = 30;

fn record_bubble_case(root: &Path) -> PathBuf {
    main_job::record_all_case(root, STEPS, RecordingLevel::Steps).1
}

/// Values decoded from the MCAP file: (topic, flat index) -> value per step, and the steps.
struct Decoded {
    steps: Vec<i64>,
    values: BTreeMap<(String, usize), BTreeMap<i64, f64>>,
    plan: RecordedPlan,
    iteration_topics: Vec<String>,
}

fn decode(mcap: &Path) -> Decoded {
    let bytes = std::fs::read(mcap).expect("read run.mcap");
    let meta = RunMetadata::from_records(&read_metadata(&bytes).unwrap()).unwrap();
    let plan = RecordedPlan::read(&bytes, &meta).unwrap();
    let mut steps = std::collections::BTreeSet::new();
    let mut values: BTreeMap<(String, usize), BTreeMap<i64, f64>> = BTreeMap::new();
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let message = message.unwrap();
        let Some((c, v)) = plan.decode(&message).unwrap() else {
            continue;
        };
        if plan.plan.channels[c].rate != Rate::Step {
            continue;
        }
        steps.insert(message.sequence as i64);
        for (k, x) in v.into_iter().enumerate() {
            values
                .entry((message.channel.topic.clone(), k))
                .or_default()
                .insert(message.sequence as i64, x);
        }
    }
    let iteration_topics = plan
        .plan
        .channels
        .iter()
        .filter(|c| c.rate == Rate::Iteration)
        .map(|c| c.topic.clone())
        .collect();
    Decoded {
        steps: steps.into_iter().collect(),
        values,
        plan,
        iteration_topics,
    }
}

/// The flat index in `/state/displacement` of field `w` of the node labelled `label`, and
/// the label.
fn displacement_w_index(plan: &RecordedPlan, node: usize) -> (usize, String) {
    let channel = plan
        .plan
        .channels
        .iter()
        .find(|c| c.topic == "/state/displacement")
        .expect("/state/displacement");
    let mut offset = 0;
    for part in &channel.message.parts {
        for field in &part.fields {
            if field.name == "w" {
                return (offset + node, field.labels[node].clone());
            }
            offset += field.count();
        }
    }
    panic!("no field w");
}

fn scalar_index(plan: &RecordedPlan, topic: &str, name: &str) -> usize {
    let channel = plan
        .plan
        .channels
        .iter()
        .find(|c| c.topic == topic)
        .unwrap_or_else(|| panic!("{topic}"));
    let mut offset = 0;
    for part in &channel.message.parts {
        for field in &part.fields {
            if field.name == name && field.len.is_none() {
                return offset;
            }
            offset += field.count();
        }
    }
    panic!("{topic}: no field {name}");
}

/// Splits a CSV line (fields quoted per RFC 4180).
fn csv_split(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut field = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(ch) = chars.next() {
        match (ch, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => out.push(std::mem::take(&mut field)),
            _ => field.push(ch),
        }
    }
    out.push(field);
    out
}

#[test]
fn export_parquet_and_csv_match_the_mcap_values() {
    let root = std::env::temp_dir().join(format!("whipsim-export-{}", std::process::id()));
    std::fs::remove_dir_all(&root).ok();
    let case = record_bubble_case(&root);
    let mcap = case.join("run.mcap");
    let decoded = decode(&mcap);
    assert!(
        decoded.steps.len() > STEPS,
        "{} recorded steps",
        decoded.steps.len()
    );

    // the columns checked: a nodal displacement, the kinetic energy, the bubble radius, a flag
    let (w_index, label) = displacement_w_index(&decoded.plan, 3);
    let kinetic = scalar_index(&decoded.plan, "/energy", "kinetic_j");
    let radius = scalar_index(&decoded.plan, "/bubble", "radius_m");
    let pulse = scalar_index(&decoded.plan, "/bubble", "pulse");
    let checked: Vec<(String, (String, usize))> = vec![
        (
            format!("state.displacement.{label}.w [m]"),
            ("/state/displacement".into(), w_index),
        ),
        ("energy.kinetic_j [J]".into(), ("/energy".into(), kinetic)),
        ("bubble.radius_m [m]".into(), ("/bubble".into(), radius)),
        ("bubble.pulse".into(), ("/bubble".into(), pulse)),
    ];
    assert_eq!(label, "node03");

    // Parquet, default output path, RUN_DIR given as the case folder
    let stats = export(&case, ExportFormat::Parquet, None).expect("export parquet");
    let parquet_path = case.join("run.parquet");
    assert_eq!(stats.path, parquet_path);
    assert_eq!(stats.rows, decoded.steps.len());
    let reader =
        ParquetRecordBatchReaderBuilder::try_new(std::fs::File::open(&parquet_path).unwrap())
            .unwrap()
            .build()
            .unwrap();
    let batches: Vec<RecordBatch> = reader.map(|b| b.unwrap()).collect();
    let batch = arrow_select_concat(&batches);
    assert_eq!(batch.num_rows(), decoded.steps.len());
    let schema = batch.schema();
    for topic in &decoded.iteration_topics {
        let prefix = topic.trim_start_matches('/').replace('/', ".");
        assert!(
            !schema
                .fields()
                .iter()
                .any(|f| f.name().starts_with(&prefix)),
            "per-iteration {topic} exported"
        );
    }
    let steps = batch
        .column_by_name("step")
        .unwrap()
        .as_any()
        .downcast_ref::<Int64Array>()
        .unwrap();
    assert_eq!(steps.values().to_vec(), decoded.steps);
    for (name, key) in &checked {
        let field = schema
            .field_with_name(name)
            .unwrap_or_else(|_| panic!("{name}"));
        let column = batch.column_by_name(name).unwrap();
        let expected = &decoded.values[key];
        if name == "bubble.pulse" {
            assert_eq!(field.metadata()["unit"], "");
            let ints = column.as_any().downcast_ref::<Int64Array>().unwrap();
            for (row, step) in decoded.steps.iter().enumerate() {
                assert_eq!(
                    ints.value(row) as f64,
                    expected[step],
                    "{name} at step {step}"
                );
            }
            continue;
        }
        let unit = name.rsplit_once(" [").unwrap().1.trim_end_matches(']');
        assert_eq!(field.metadata()["unit"], unit, "{name}");
        assert_eq!(field.metadata()["topic"], key.0, "{name}");
        let floats = column.as_any().downcast_ref::<Float64Array>().unwrap();
        assert_eq!(floats.null_count(), 0, "{name}");
        for (row, step) in decoded.steps.iter().enumerate() {
            assert_eq!(
                floats.value(row).to_bits(),
                expected[step].to_bits(),
                "{name} at step {step}"
            );
        }
    }
    let moving = &decoded.values[&checked[0].1];
    assert!(moving.values().any(|&w| w != 0.0), "the hull moves");

    // the same table in batches of 3 rows (row groups of 6): the streaming writer's batch
    // boundaries change nothing
    let batched_path = root.join("batched.parquet");
    let batched = export_in_batches(&case, ExportFormat::Parquet, Some(&batched_path), Some(3))
        .expect("export parquet in batches");
    assert_eq!(batched.rows, decoded.steps.len());
    let file = std::fs::File::open(&batched_path).unwrap();
    let builder = ParquetRecordBatchReaderBuilder::try_new(file).unwrap();
    let groups = builder.metadata().num_row_groups();
    assert_eq!(groups, decoded.steps.len().div_ceil(6), "row groups");
    let parts: Vec<RecordBatch> = builder.build().unwrap().map(|b| b.unwrap()).collect();
    assert_eq!(parts[0].schema(), schema, "same schema");
    let mut row = 0;
    for part in &parts {
        for (k, column) in part.columns().iter().enumerate() {
            let whole = batch.column(k).slice(row, part.num_rows());
            assert_eq!(column.to_data(), whole.to_data(), "column {k} at row {row}");
        }
        row += part.num_rows();
    }
    assert_eq!(row, decoded.steps.len());

    // CSV, explicit --out, RUN_DIR given as the run.mcap path
    let csv_path = root.join("table.csv");
    export(&mcap, ExportFormat::Csv, Some(&csv_path)).expect("export csv");
    let text = std::fs::read_to_string(&csv_path).unwrap();
    let mut lines = text.lines();
    let header = csv_split(lines.next().unwrap());
    assert_eq!(header.len(), schema.fields().len());
    let rows: Vec<Vec<String>> = lines.map(csv_split).collect();
    assert_eq!(rows.len(), decoded.steps.len());
    for (name, key) in &checked {
        let col = header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("{name}"));
        let expected = &decoded.values[key];
        for (row, step) in rows.iter().zip(&decoded.steps) {
            assert_eq!(row[0].parse::<i64>().unwrap(), *step);
            let v: f64 = row[col].parse().unwrap();
            assert_eq!(
                v.to_bits(),
                expected[step].to_bits(),
                "{name} at step {step}"
            );
        }
    }

    // a file cut off in its middle (a killed run not yet recovered): the error names the file
    // once and says what to do
    let cut = root.join("cut.mcap");
    let bytes = std::fs::read(&mcap).unwrap();
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let err = export(&cut, ExportFormat::Csv, Some(&root.join("cut.csv")))
        .unwrap_err()
        .to_string();
    assert_eq!(err.matches("cut.mcap").count(), 1, "{err}");
    assert!(err.contains("whipsim recover"), "{err}");
    assert!(!root.join("cut.csv").exists(), "no partial table");

    // a folder without run.mcap: the error names it
    let err = export(&root, ExportFormat::Csv, None)
        .unwrap_err()
        .to_string();
    assert!(err.contains(root.to_str().unwrap()), "{err}");
    std::fs::remove_dir_all(&root).ok();
}

/// All batches as one.
fn arrow_select_concat(batches: &[RecordBatch]) -> RecordBatch {
    assert_eq!(batches.len(), 1, "one row group, one batch at this size");
    batches[0].clone()
}

/// The output of `whipsim export` that is not a regular file: `--out /dev/stdout` sends the
/// table down a pipe (the "wrote" line goes to stderr, so the table stays whole), a FIFO is
/// written in place, and a character device stays one. Before, the export was written beside
/// the target and renamed over it: run as root, `--out /dev/full` turned the device into a
/// regular file, and `--out /dev/stdout` hung (the output check read the pipe for an MCAP
/// magic that only the command itself would write). A folder is refused, naming it.
#[test]
fn export_writes_pipes_and_devices_in_place_and_refuses_a_folder() {
    use std::os::unix::fs::FileTypeExt;
    use std::process::{Command, Stdio};
    let root = std::env::temp_dir().join(format!("whipsim-export-special-{}", std::process::id()));
    std::fs::remove_dir_all(&root).ok();
    let case = record_bubble_case(&root);
    let whipsim = env!("CARGO_BIN_EXE_whipsim");
    let expected = export(&case, ExportFormat::Csv, Some(&root.join("table.csv"))).unwrap();
    let table = std::fs::read_to_string(&expected.path).unwrap();

    // stdout, a pipe
    let piped = Command::new(whipsim)
        .args(["export", "--format", "csv", "--out", "/dev/stdout"])
        .arg(&case)
        .stdin(Stdio::null())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&piped.stderr);
    assert!(piped.status.success(), "{stderr}");
    assert_eq!(String::from_utf8_lossy(&piped.stdout), table);
    assert!(stderr.contains("wrote /dev/stdout"), "{stderr}");

    // a FIFO, read by another process while the export writes it
    let fifo = root.join("table.fifo");
    let c_path = std::ffi::CString::new(fifo.as_os_str().as_encoded_bytes()).unwrap();
    // SAFETY: mkfifo(3) on a NUL-terminated path this test owns
    assert_eq!(unsafe { libc::mkfifo(c_path.as_ptr(), 0o600) }, 0);
    let copy = root.join("from_fifo.csv");
    let mut reader = Command::new("cat")
        .arg(&fifo)
        .stdout(std::fs::File::create(&copy).unwrap())
        .spawn()
        .unwrap();
    let status = Command::new(whipsim)
        .args(["export", "--format", "csv", "--out"])
        .arg(&fifo)
        .arg(&case)
        .status()
        .unwrap();
    assert!(status.success());
    assert!(reader.wait().unwrap().success());
    assert_eq!(std::fs::read_to_string(&copy).unwrap(), table);
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());

    // a character device stays one
    let status = Command::new(whipsim)
        .args(["export", "--format", "parquet", "--out", "/dev/null"])
        .arg(&case)
        .status()
        .unwrap();
    assert!(status.success());
    assert!(std::fs::metadata("/dev/null")
        .unwrap()
        .file_type()
        .is_char_device());

    // a folder is refused, and left as it was
    let folder = root.join("folder");
    std::fs::create_dir_all(&folder).unwrap();
    let refused = Command::new(whipsim)
        .args(["export", "--format", "csv", "--out"])
        .arg(&folder)
        .arg(&case)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert!(!refused.status.success());
    assert!(stderr.contains("is a folder"), "{stderr}");
    assert_eq!(std::fs::read_dir(&folder).unwrap().count(), 0);
    std::fs::remove_dir_all(&root).ok();
}
