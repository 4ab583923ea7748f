//! `timeseries.csv` written while the run goes on: blocks of recorded rows go to a thread of
//! their own, which formats and writes them, so the second core formats the first part of the
//! file while the first one simulates (issue 17: the simulation runs on one core, and the CSV
//! was the larger half of a `frenet run --no-plots`). The rows the thread has not been given
//! when the run ends are formatted on rayon's workers, a round of blocks at a time into reused
//! buffers, and appended. The bytes are those of [`crate::output::write_timeseries_csv`].
//!
//! Where the rows live during the run:
//! - [`CsvStream::create`]: in the run's recorder as always (figures are drawn from it), each
//!   block copied out of it when it is handed over;
//! - [`CsvStream::create_file_only`]: only in the stream's own blocks, which the thread hands
//!   back once written. The recorder stays empty, and the run touches the memory of the blocks
//!   in flight instead of every row's (the paper case's 16.5 MB, first touched on the
//!   simulation's thread: ~4000 page faults).
//!
//! The run never waits for the thread: a block is handed over only when the thread's queue
//! has room, otherwise it waits (in the recorder, or in the stream's queue of blocks reserved
//! for the whole run) for the next try, so the time loop stays allocation-free and its speed
//! does not depend on the disk.

use std::collections::VecDeque;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, SyncSender, TryRecvError, TrySendError, sync_channel};
use std::thread::JoinHandle;

use crate::closed_loop::ClosedLoop;
use crate::csv_rows::{CsvText, RowFormat};
use crate::output::WriteError;
use crate::recorder::Recorder;

/// Rows handed over at once at least (fewer wait for the next sample) ...
const MIN_BLOCK_ROWS: usize = 256;
/// ... and at most (the size of each buffer); the rows of a file-only stream's block. Small
/// enough that the blocks still queued when the run ends are formatted quickly.
const MAX_BLOCK_ROWS: usize = 512;
/// Blocks queued for the writer thread at most.
const BUFFERS: usize = 2;
/// Rows of the rest formatted per rayon worker and round after the run ([`CsvStream::finish`]).
const TAIL_BLOCK_ROWS: usize = 256;
/// Written texts of the rest held for reuse at most (more are freed).
const TAIL_TEXTS_KEPT: usize = 8;

/// What the writer thread is given: rows to format and write (during the run), or text
/// formatted by rayon's workers to write (the rest, after it), in the file's order.
enum Job {
    Rows(Vec<f64>),
    Text(CsvText),
}

/// A `timeseries.csv` being written: [`CsvStream::create`] (or
/// [`CsvStream::create_file_only`]) before the run, [`crate::Simulation::run_streaming`]
/// feeds it, [`CsvStream::finish`] completes the file.
pub struct CsvStream {
    path: PathBuf,
    file: Option<File>,
    file_only: bool,
    active: Option<Active>,
}

/// The writer thread and the run's end of its channels.
struct Active {
    format: RowFormat,
    rows: Rows,
    /// Rows handed over so far (the file holds, or will hold, rows 0..sent).
    sent: usize,
    full: SyncSender<Job>,
    empty: Receiver<Vec<f64>>,
    /// Texts the thread has written, handed back for the next round of the rest.
    written: Receiver<CsvText>,
    /// The thread gave up (a write failed): nothing more is handed over; `finish` reports it.
    dead: bool,
    writer: JoinHandle<std::io::Result<File>>,
}

/// Where the rows wait for the writer thread.
enum Rows {
    /// In the recorder; `spare` are the buffers they are copied into at hand-over.
    InRecorder { spare: Vec<Vec<f64>> },
    /// In the stream: the block being filled, the full ones not yet handed over (oldest
    /// first), and untouched blocks reserved for the whole run (used when the thread has not
    /// handed one back yet).
    InBlocks {
        current: Vec<f64>,
        waiting: VecDeque<Vec<f64>>,
        fresh: Vec<Vec<f64>>,
    },
}

impl CsvStream {
    /// Creates `path` (truncating it): nothing is written until the run begins. The run's
    /// recorder keeps its rows.
    pub fn create(path: &Path) -> Result<Self, WriteError> {
        let file = File::create(path).map_err(|e| WriteError {
            file: path.display().to_string(),
            message: e.to_string(),
        })?;
        Ok(CsvStream {
            path: path.to_path_buf(),
            file: Some(file),
            file_only: false,
            active: None,
        })
    }

    /// [`CsvStream::create`] for a run whose rows are wanted only in the file (no figures):
    /// the run's recorder stays empty, and the rows live in the stream's blocks until written.
    pub fn create_file_only(path: &Path) -> Result<Self, WriteError> {
        Ok(CsvStream {
            file_only: true,
            ..CsvStream::create(path)?
        })
    }

    /// The run's columns are known (`rows` rows expected): starts the writer thread with the
    /// header. Returns whether the stream takes the rows itself (a file-only stream whose
    /// thread started): then the run records into [`CsvStream::record`], not into its
    /// recorder. A second call (a second run into the same stream) is ignored; the first run's
    /// rows are the file's.
    pub(crate) fn begin(&mut self, names: &[String], rows: usize) -> bool {
        let Some(file) = self.file.take() else {
            return false;
        };
        let format = RowFormat::new(names);
        let width = format.width;
        let thread_format = format.clone();
        let (full, full_rx) = sync_channel::<Job>(BUFFERS);
        // Room for every block or text the thread can hold: it never drops one it could hand
        // back.
        let (empty_tx, empty) = sync_channel::<Vec<f64>>(BUFFERS + 1);
        // Not sized by rayon's pool: starting it here would start its threads during the run.
        let (written_tx, written) = sync_channel::<CsvText>(TAIL_TEXTS_KEPT);
        let mut header = names.join(",").into_bytes();
        header.push(b'\n');
        let writer = std::thread::Builder::new().name("frenet-csv".into()).spawn(
            move || -> std::io::Result<File> {
                // Blocks of text are written whole: no buffer in between to copy them through.
                let mut out = file;
                out.write_all(&header)?;
                let mut text = CsvText::for_rows(MAX_BLOCK_ROWS, width);
                for job in full_rx {
                    match job {
                        Job::Rows(block) => {
                            text.clear();
                            thread_format.format_rows(&mut text, &block);
                            out.write_all(text.as_bytes())?;
                            // Never blocks: a full queue or a run that has ended does not
                            // need it.
                            let _ = empty_tx.try_send(block);
                        }
                        Job::Text(rest) => {
                            out.write_all(rest.as_bytes())?;
                            let _ = written_tx.try_send(rest);
                        }
                    }
                }
                out.flush()?;
                Ok(out)
            },
        );
        let writer = match writer {
            Ok(w) => w,
            // No thread: the whole file is written by `finish` from the recorder (the file was
            // moved into the closure that failed to start, so reopen it there).
            Err(_) => return false,
        };
        let block = || Vec::with_capacity(MAX_BLOCK_ROWS * width);
        let rows_in = if self.file_only {
            let blocks = rows.div_ceil(MAX_BLOCK_ROWS) + 1;
            Rows::InBlocks {
                current: block(),
                waiting: VecDeque::with_capacity(blocks),
                fresh: (0..blocks).map(|_| block()).collect(),
            }
        } else {
            Rows::InRecorder {
                spare: (0..BUFFERS).map(|_| block()).collect(),
            }
        };
        self.active = Some(Active {
            format,
            rows: rows_in,
            sent: 0,
            full,
            empty,
            written,
            dead: false,
            writer,
        });
        self.file_only
    }

    /// After each recorded row of a stream that leaves the rows in the recorder: hands the
    /// rows not yet handed over to the writer thread when there are enough of them and the
    /// thread's queue has room. Never blocks, never allocates.
    #[inline]
    pub(crate) fn offer(&mut self, data: &[f64]) {
        let Some(a) = &mut self.active else {
            return;
        };
        let rows = data.len() / a.format.width;
        if a.dead || rows - a.sent < MIN_BLOCK_ROWS {
            return;
        }
        a.hand_over_from(data, rows);
    }

    /// The row of the evaluation `cl.out` at (t, x), for a stream that took the rows
    /// ([`CsvStream::begin`] returned true). A full block is handed over, or queued when the
    /// thread's queue is full. Never blocks; allocates only past the rows announced to
    /// `begin`.
    #[inline]
    pub(crate) fn record(&mut self, t: f64, x: &[f64], cl: &ClosedLoop) {
        self.push_row_with(|block| crate::recorder::row_into(t, x, cl, |v| block.push(v)));
    }

    /// [`CsvStream::record`] of the row that `fill` appends to the block.
    #[inline]
    fn push_row_with(&mut self, fill: impl FnOnce(&mut Vec<f64>)) {
        let Some(a) = &mut self.active else {
            return;
        };
        let Rows::InBlocks { current, .. } = &mut a.rows else {
            return;
        };
        fill(current);
        if current.len() >= MAX_BLOCK_ROWS * a.format.width {
            a.block_full();
        }
    }

    /// Rows handed to the writer thread so far (the rest is formatted by `finish`).
    pub fn rows_streamed(&self) -> usize {
        self.active.as_ref().map_or(0, |a| a.sent)
    }

    /// Completes the file with the rows not yet written, and closes it. Rows are those of the
    /// run that fed the stream: from `rec` if they stayed there (or all of `rec` if no run
    /// did), else from the stream's own blocks.
    pub fn finish(mut self, rec: &Recorder) -> Result<PathBuf, WriteError> {
        let err = |message: String| WriteError {
            file: self.path.display().to_string(),
            message,
        };
        let Some(a) = self.active.take() else {
            // Never begun (or no thread could be started): the whole file, now.
            let mut f = match self.file.take() {
                Some(f) => f,
                None => File::create(&self.path).map_err(|e| err(e.to_string()))?,
            };
            crate::output::write_timeseries_csv(&mut f, rec).map_err(|e| err(e.to_string()))?;
            return Ok(self.path);
        };
        let Active {
            format,
            rows,
            sent,
            full,
            written,
            writer,
            ..
        } = a;
        let width = format.width;
        let piece = TAIL_BLOCK_ROWS * width;
        // The rows not handed over, in order, cut into pieces of at most TAIL_BLOCK_ROWS.
        let pieces: Vec<&[f64]> = match &rows {
            Rows::InRecorder { .. } => {
                let rows = rec.data.len() / width;
                rec.data[sent.min(rows) * width..rows * width]
                    .chunks(piece)
                    .collect()
            }
            Rows::InBlocks {
                current, waiting, ..
            } => waiting
                .iter()
                .chain(std::iter::once(current))
                .flat_map(|b| b.chunks(piece))
                .collect(),
        };
        // A round at a time: a piece per rayon worker formatted in parallel, the texts queued
        // for the thread, which writes them after the blocks it still has, in order, while
        // the next round is formatted. Texts are reused once written (fresh ones for the
        // whole rest cost a page fault per 4 KiB they grew into: with the recorder's, ~15 % of
        // a `--no-plots` run under perf); the thread's queue holds BUFFERS, so at most a few
        // rounds are in flight.
        let parts = rayon::current_num_threads().max(1);
        'rounds: for round in pieces.chunks(parts) {
            let mut texts: Vec<CsvText> = round
                .iter()
                .map(|_| {
                    written
                        .try_recv()
                        .unwrap_or_else(|_| CsvText::for_rows(TAIL_BLOCK_ROWS, width))
                })
                .collect();
            {
                use rayon::prelude::*;
                texts
                    .par_iter_mut()
                    .zip(round.par_iter())
                    .for_each(|(text, piece)| {
                        text.clear();
                        format.format_rows(text, piece);
                    });
            }
            for text in texts {
                if full.send(Job::Text(text)).is_err() {
                    break 'rounds;
                }
            }
        }
        // Nothing more: the thread writes what it has and returns the file.
        drop(full);
        writer
            .join()
            .map_err(|_| err("the CSV writer thread panicked".into()))?
            .map_err(|e| err(e.to_string()))?;
        Ok(self.path)
    }
}

impl Active {
    /// Copies the recorder's rows sent..min(rows, sent + MAX_BLOCK_ROWS) into a free buffer
    /// and hands it to the thread, if a buffer is free.
    fn hand_over_from(&mut self, data: &[f64], rows: usize) {
        let Rows::InRecorder { spare } = &mut self.rows else {
            return;
        };
        let mut buf = match spare.pop() {
            Some(b) => b,
            None => match self.empty.try_recv() {
                Ok(b) => b,
                Err(TryRecvError::Empty) => return,
                Err(TryRecvError::Disconnected) => {
                    self.dead = true;
                    return;
                }
            },
        };
        let end = rows.min(self.sent + MAX_BLOCK_ROWS);
        buf.clear();
        let width = self.format.width;
        buf.extend_from_slice(&data[self.sent * width..end * width]);
        // Never blocks: the channel holds as many blocks as there are buffers.
        match self.full.try_send(Job::Rows(buf)) {
            Ok(()) => self.sent = end,
            Err(_) => self.dead = true,
        }
    }

    /// A file-only stream's block is full: it joins the queue, as many queued blocks as the
    /// thread takes are handed over, and the next block is one the thread handed back, else an
    /// untouched reserved one.
    fn block_full(&mut self) {
        let Rows::InBlocks {
            current,
            waiting,
            fresh,
        } = &mut self.rows
        else {
            return;
        };
        let width = self.format.width;
        let next = match self.empty.try_recv() {
            Ok(mut b) => {
                b.clear();
                b
            }
            // Past the announced rows (never, for a run's own count): one more block.
            Err(_) => fresh
                .pop()
                .unwrap_or_else(|| Vec::with_capacity(MAX_BLOCK_ROWS * width)),
        };
        waiting.push_back(std::mem::replace(current, next));
        while !self.dead
            && let Some(block) = waiting.pop_front()
        {
            let rows = block.len() / width;
            match self.full.try_send(Job::Rows(block)) {
                Ok(()) => self.sent += rows,
                // The queue is full: the block waits for the next try.
                Err(TrySendError::Full(job)) => {
                    if let Job::Rows(block) = job {
                        waiting.push_front(block);
                    }
                    break;
                }
                // The thread stopped (a failed write, reported by `finish`).
                Err(TrySendError::Disconnected(job)) => {
                    if let Job::Rows(block) = job {
                        waiting.push_front(block);
                    }
                    self.dead = true;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A one-joint recorder of `rows` rows of distinct values over many magnitudes (the
    /// formatting itself is tested elsewhere).
    fn recorder_of(rows: usize) -> Recorder {
        let mut rec = Recorder::new(1, &[], false, rows, true);
        rec.data = (0..rec.width * rows)
            .map(|i| (i as f64 * 0.37 - 1e3) * 1.1_f64.powi(i as i32 % 40))
            .collect();
        rec
    }

    /// A fresh directory of this process and the CSV path in it.
    fn scratch(tag: &str) -> (std::path::PathBuf, std::path::PathBuf) {
        let dir = std::env::temp_dir().join(format!("frenet-csv-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("timeseries.csv");
        (dir, path)
    }

    #[test]
    fn the_rows_left_at_the_end_are_written_in_rounds_as_after_the_run() {
        // Several rounds of blocks and a short last one, after a block streamed during "the run".
        let rows = 5 * TAIL_BLOCK_ROWS + 17;
        let rec = recorder_of(rows);
        let (dir, path) = scratch("rounds");
        let mut stream = CsvStream::create(&path).unwrap();
        assert!(!stream.begin(rec.names(), rows));
        stream.offer(&rec.data[..rec.width * 300]);
        assert_eq!(stream.rows_streamed(), 300);
        stream.finish(&rec).unwrap();
        let mut expected = Vec::new();
        crate::output::write_timeseries_csv(&mut expected, &rec).unwrap();
        let written = std::fs::read(&path).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(written == expected, "the streamed file differs");
    }

    #[test]
    fn a_file_only_stream_fed_faster_than_it_writes_keeps_every_row_in_order() {
        // Rows pushed as fast as they can be: blocks queue up while the thread formats, and
        // are handed over as its queue frees (or left for `finish`).
        let rows = 20 * MAX_BLOCK_ROWS + 5;
        let rec = recorder_of(rows);
        let (dir, path) = scratch("queue");
        let mut stream = CsvStream::create_file_only(&path).unwrap();
        assert!(stream.begin(rec.names(), rows));
        let mut queued_while_busy = false;
        for row in rec.data.chunks_exact(rec.width) {
            stream.push_row_with(|block| block.extend_from_slice(row));
            if let Some(Active {
                rows: Rows::InBlocks { waiting, .. },
                ..
            }) = &stream.active
            {
                queued_while_busy |= !waiting.is_empty();
            }
        }
        assert!(
            queued_while_busy,
            "the thread was never busy: the queue went untested"
        );
        let empty = Recorder::new(1, &[], false, 0, false);
        stream.finish(&empty).unwrap();
        let mut expected = Vec::new();
        crate::output::write_timeseries_csv(&mut expected, &rec).unwrap();
        let written = std::fs::read(&path).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(written == expected, "the file-only stream's file differs");
    }
}
