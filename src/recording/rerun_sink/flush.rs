//! When the Rerun sink sends what it buffered: an entity at its own chunk size, the largest
//! entities when all buffers hold [`BLOCK_BYTES`], the drawings at [`DRAWING_CHUNK_BYTES`],
//! everything at a wall-time bound (the crash bound) and once near the run's end
//! ([`TAIL_FRACTION`]). The chunk sizes of one entity are [`super::super::rerun_entity`]'s.

use super::*;

/// When all buffers hold this many bytes, the largest are sent until half is left (bounds the
/// memory held). This bound, not the step count, sets how large a long run's chunks are, and so
/// how many there are: the `.rrd` footer's index, which Rerun's encoder holds until the file
/// closes, costs ≈ 2.1 kB per chunk (heaptrack), so chunks ≈ data × entities / this bound.
pub(super) const BLOCK_BYTES: usize = 24 << 20;
/// The 3-D scene's frames, the section bars' and the Newton views' rows (each a few entities)
/// are sent when they hold this many bytes (or at the wall-time bound): before, every 10 000
/// or 20 000 steps, a quarter of a long run's chunks. 1 MiB (was 4): these buffers fill slowly
/// (the section bars took ≈ 8 × 10⁵ steps of the memory benchmark's beam to reach 4 MiB), so
/// at 4 MiB a run's peak memory still rose between 10⁵ and 10⁶ steps for them alone; peak RSS
/// of that beam at 10⁵ / 10⁶ steps (three runs each, medians): `steps` 118 / 130 → 106 /
/// 115 MB, `full` 121 / 131 → 111 / 119 MB; the main job's time unchanged (0.99× CPU).
pub(super) const DRAWING_CHUNK_BYTES: usize = 1 << 20;
/// Everything buffered is sent at least this often (wall time), so that a `kill -9` or a power
/// loss costs the `.rrd` at most this much of the run (the MCAP file: its last 4 MiB chunk).
const DURABLE_FLUSH_INTERVAL: std::time::Duration = std::time::Duration::from_secs(10);
/// Streaming live, everything buffered is sent at least this often (wall time).
const LIVE_FLUSH_INTERVAL: std::time::Duration = std::time::Duration::from_millis(250);
/// Everything buffered is sent once when the run is this fraction of its planned steps from
/// its end (1/`TAIL_FRACTION`), so that what is left to encode after the last step — the
/// process's tail, when the solver is done and the `.rrd` is not — is that last part of the
/// run instead of up to a chunk per entity (≈ a fifth of the main job's `.rrd`).
pub(super) const TAIL_FRACTION: i64 = 16;

impl RerunSink {
    /// Sends one entity's buffered rows as one chunk. `own_size`: the entity reached its own
    /// chunk size (not the shared bound, nor a flush of everything): its next chunk will be sent
    /// at its next chunk size, so room for exactly that is reserved (no regrowth, no copies).
    pub(super) fn flush_entity(
        &mut self,
        entity: usize,
        own_size: bool,
    ) -> Result<(), RecordingError> {
        let e = &mut self.entities[entity];
        if !e.labels_logged && !e.steps.is_empty() {
            let names = SeriesLines::new()
                .with_names(e.labels.iter().map(|l| format!("{}{l}", self.label_prefix)));
            // an empty colour batch would make every series the viewer's one fallback
            // colour: give colours only when this sink has its own (compare's runs)
            let lines = if self.series_colours.is_empty() {
                names
            } else {
                names.with_colors(
                    self.series_colours
                        .iter()
                        .cycle()
                        .take(e.labels.len())
                        .copied(),
                )
            };
            self.rec
                .log_static(e.path.as_str(), &lines)
                .map_err(|err| rerun_error("series names", err))?;
            e.labels_logged = true;
        }
        if e.steps.is_empty() {
            return Ok(());
        }
        self.buffered_bytes = self.buffered_bytes.saturating_sub(e.bytes());
        e.sent_bytes += e.bytes();
        let rows = e.steps.len();
        let sorted = non_decreasing(&e.steps)
            && non_decreasing(&e.times)
            && (!e.per_iteration || non_decreasing(&e.iterations));
        let mut indexes = vec![
            TimeColumn::new_sequence(STEP_TIMELINE, renew(&mut e.steps)),
            TimeColumn::new_duration_secs(TIME_TIMELINE, renew(&mut e.times)),
        ];
        if e.per_iteration {
            indexes.push(TimeColumn::new_sequence(
                ITERATION_TIMELINE,
                renew(&mut e.iterations),
            ));
        }
        // straight into an Arrow array: no per-value conversion
        let values = Float64Array::from(renew(&mut e.values));
        if own_size {
            e.reserve_next_chunk();
        }
        let column = SerializedComponentBatch::new(
            Arc::new(values) as ArrayRef,
            Scalars::descriptor_scalars(),
        )
        .partitioned(vec![e.labels.len(); rows])
        .map_err(|err| rerun_error("scalars", err))?;
        if sorted {
            send_sorted_columns(&self.rec, &e.path, indexes, column)
                .map_err(|err| rerun_error(&e.path, err))
        } else {
            self.rec
                .send_columns(e.path.as_str(), indexes, [column])
                .map_err(|err| rerun_error(&e.path, err))
        }
    }

    /// Sends everything buffered.
    pub fn flush(&mut self) -> Result<(), RecordingError> {
        self.rows_in_block = 0;
        self.last_flush = std::time::Instant::now();
        // a write error of an earlier block (the file and the OS error) stops the run now
        if let Some(file) = &self.file {
            file.check()?;
        }
        for entity in 0..self.entities.len() {
            self.flush_entity(entity, false)?;
        }
        self.buffered_bytes = 0;
        if let Some(scene) = &mut self.scene {
            scene.flush(&self.rec)?;
        }
        if let Some(bars) = &mut self.sections {
            bars.flush(&self.rec)?;
        }
        if let Some(views) = &mut self.newton_views {
            views.flush(&self.rec)?;
        }
        Ok(())
    }

    /// After a step: sends the entities whose buffer reached its chunk size (each alone, one
    /// chunk each; [`FIRST_CHUNK_BYTES`], growing to
    /// [`super::rerun_entity::ENTITY_CHUNK_BYTES`]); when all buffers hold [`BLOCK_BYTES`], the
    /// largest entities until half of that is left; the scene, the section bars and the Newton
    /// views when each holds [`DRAWING_CHUNK_BYTES`]; everything when `block_steps` steps are
    /// buffered or, streaming live, every [`LIVE_FLUSH_INTERVAL`] of wall time, else every
    /// [`DURABLE_FLUSH_INTERVAL`]. No step count sends every entity (a block of 20 000 steps
    /// did, before): a chunk per entity per block made a long run's chunk count, and so the
    /// footer's index held in memory, grow with the run for no durability gained.
    pub(super) fn maybe_flush(&mut self) -> Result<(), RecordingError> {
        self.rows_in_block += 1;
        let interval = if self.live {
            LIVE_FLUSH_INTERVAL
        } else {
            DURABLE_FLUSH_INTERVAL
        };
        if self.rows_in_block >= self.block_steps || self.last_flush.elapsed() >= interval {
            return self.flush();
        }
        if self.buffered_bytes >= BLOCK_BYTES {
            let mut by_size: Vec<(usize, usize)> = self
                .entities
                .iter()
                .enumerate()
                .map(|(k, e)| (e.bytes(), k))
                .collect();
            by_size.sort_unstable_by(|a, b| b.cmp(a));
            for (_, entity) in by_size {
                if self.buffered_bytes < BLOCK_BYTES / 2 {
                    break;
                }
                self.flush_entity(entity, false)?;
            }
        } else if self.buffered_bytes >= FIRST_CHUNK_BYTES {
            for entity in 0..self.entities.len() {
                if self.entities[entity].full() {
                    self.flush_entity(entity, true)?;
                }
            }
        }
        if let Some(scene) = self
            .scene
            .as_mut()
            .filter(|s| s.buffered_bytes() >= DRAWING_CHUNK_BYTES)
        {
            scene.flush(&self.rec)?;
        }
        if let Some(bars) = self
            .sections
            .as_mut()
            .filter(|b| b.buffered_bytes() >= DRAWING_CHUNK_BYTES)
        {
            bars.flush(&self.rec)?;
        }
        if let Some(views) = self
            .newton_views
            .as_mut()
            .filter(|v| v.buffered_bytes() >= DRAWING_CHUNK_BYTES)
        {
            views.flush(&self.rec)?;
        }
        Ok(())
    }
}
