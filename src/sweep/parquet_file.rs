//! The sweep table as Parquet (zstd-compressed): Float64, Int64 and Utf8 columns, nullable,
//! one row group, readable by pandas, polars, DuckDB and Arrow.

use super::table::{ColumnValues, Table};
use arrow_array::{ArrayRef, Float64Array, Int64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema};
use std::path::Path;
use std::sync::Arc;

/// Writes `table` to `path` (atomically: a temporary file, then rename).
pub fn write(table: &Table, path: &Path) -> anyhow::Result<()> {
    let mut fields = Vec::new();
    let mut arrays: Vec<ArrayRef> = Vec::new();
    for c in &table.columns {
        let (kind, array): (DataType, ArrayRef) = match &c.values {
            ColumnValues::Float(v) => (DataType::Float64, Arc::new(Float64Array::from(v.clone()))),
            ColumnValues::Integer(v) => (DataType::Int64, Arc::new(Int64Array::from(v.clone()))),
            ColumnValues::Text(v) => (
                DataType::Utf8,
                Arc::new(StringArray::from(
                    v.iter().map(|s| s.as_deref()).collect::<Vec<_>>(),
                )),
            ),
        };
        fields.push(Field::new(&c.name, kind, true));
        arrays.push(array);
    }
    let schema = Arc::new(Schema::new(fields));
    let batch = RecordBatch::try_new(schema.clone(), arrays)?;
    let props = parquet::file::properties::WriterProperties::builder()
        .set_compression(parquet::basic::Compression::ZSTD(
            parquet::basic::ZstdLevel::default(),
        ))
        .build();
    let tmp = path.with_extension(format!("parquet.tmp{}", std::process::id()));
    let file = std::fs::File::create(&tmp)
        .map_err(|e| anyhow::anyhow!("cannot create {}: {e}", tmp.display()))?;
    let mut writer = parquet::arrow::ArrowWriter::try_new(file, schema, Some(props))?;
    writer.write(&batch)?;
    writer.close()?;
    std::fs::rename(&tmp, path)
        .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use arrow_array::Array;
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

    #[test]
    fn parquet_reads_back_the_same_values() {
        let mut t = Table::default();
        t.push("x_m", ColumnValues::Float(vec![Some(0.1 + 0.2), None]));
        t.push("n", ColumnValues::Integer(vec![Some(3), Some(-1)]));
        t.push("s", ColumnValues::Text(vec![None, Some("ok".into())]));
        let dir = std::env::temp_dir().join(format!("whipsim-pq-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.parquet");
        write(&t, &path).unwrap();
        let reader = ParquetRecordBatchReaderBuilder::try_new(std::fs::File::open(&path).unwrap())
            .unwrap()
            .build()
            .unwrap();
        let batches: Vec<RecordBatch> = reader.map(|b| b.unwrap()).collect();
        let b = &batches[0];
        let x = b.column(0).as_any().downcast_ref::<Float64Array>().unwrap();
        assert_eq!(x.value(0), 0.1 + 0.2);
        assert!(x.is_null(1));
        let n = b.column(1).as_any().downcast_ref::<Int64Array>().unwrap();
        assert_eq!(n.value(1), -1);
        let s = b.column(2).as_any().downcast_ref::<StringArray>().unwrap();
        assert!(s.is_null(0));
        assert_eq!(s.value(1), "ok");
        std::fs::remove_dir_all(&dir).ok();
    }
}
