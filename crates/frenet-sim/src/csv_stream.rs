//! `timeseries.csv` written while the run goes on: blocks of recorded rows are copied to a
//! thread of their own, which formats and writes them, so the second core formats the first
//! part of the file while the first one simulates (issue 17: the simulation runs on one core,
//! and the CSV was the larger half of a `frenet run --no-plots`). The rows the thread has not
//! been given when the run ends are formatted on rayon's workers, a round of blocks at a time
//! into reused buffers, and appended. The bytes are
//! those of [`crate::output::write_timeseries_csv`].
//!
//! The run never waits for the thread: a block is handed over only when one of the
//! preallocated buffers is free, otherwise the rows wait in the recorder for the next try, so
//! the time loop stays allocation-free and its speed does not depend on the disk.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, SyncSender, TryRecvError, sync_channel};
use std::thread::JoinHandle;

use crate::csv_rows::{CsvText, RowFormat};
use crate::output::WriteError;
use crate::recorder::Recorder;

/// Rows handed over at once at least (fewer wait for the next sample) ...
const MIN_BLOCK_ROWS: usize = 256;
/// ... and at most (the size of each buffer).
const MAX_BLOCK_ROWS: usize = 1024;
/// Buffers in flight between the run and the writer thread.
const BUFFERS: usize = 2;
/// Rows of the rest formatted per rayon worker and round after the run ([`CsvStream::finish`]).
const TAIL_BLOCK_ROWS: usize = 256;

/// A `timeseries.csv` being written: [`CsvStream::create`] before the run,
/// [`crate::Simulation::run_streaming`] feeds it, [`CsvStream::finish`] completes the file.
pub struct CsvStream {
    path: PathBuf,
    file: Option<File>,
    active: Option<Active>,
}

/// The writer thread and the run's end of its channels.
struct Active {
    format: RowFormat,
    /// Rows handed over so far (the file holds, or will hold, rows 0..sent).
    sent: usize,
    spare: Vec<Vec<f64>>,
    full: SyncSender<Vec<f64>>,
    empty: Receiver<Vec<f64>>,
    /// The thread gave up (a write failed): nothing more is handed over; `finish` reports it.
    dead: bool,
    writer: JoinHandle<std::io::Result<File>>,
}

impl CsvStream {
    /// Creates `path` (truncating it): nothing is written until the run begins.
    pub fn create(path: &Path) -> Result<Self, WriteError> {
        let file = File::create(path).map_err(|e| WriteError {
            file: path.display().to_string(),
            message: e.to_string(),
        })?;
        Ok(CsvStream {
            path: path.to_path_buf(),
            file: Some(file),
            active: None,
        })
    }

    /// The run's columns are known: starts the writer thread with the header. A second call
    /// (a second run into the same stream) is ignored; the first run's rows are the file's.
    pub(crate) fn begin(&mut self, names: &[String]) {
        let Some(file) = self.file.take() else {
            return;
        };
        let format = RowFormat::new(names);
        let width = format.width;
        let thread_format = format.clone();
        let (full, full_rx) = sync_channel::<Vec<f64>>(BUFFERS);
        let (empty_tx, empty) = sync_channel::<Vec<f64>>(BUFFERS);
        let mut header = names.join(",").into_bytes();
        header.push(b'\n');
        let writer = std::thread::Builder::new().name("frenet-csv".into()).spawn(
            move || -> std::io::Result<File> {
                // Blocks of text are written whole: no buffer in between to copy them through.
                let mut out = file;
                out.write_all(&header)?;
                let mut text = CsvText::for_rows(MAX_BLOCK_ROWS, width);
                for block in full_rx {
                    text.clear();
                    thread_format.format_rows(&mut text, &block);
                    out.write_all(text.as_bytes())?;
                    // Never blocks: a full queue or a run that has ended does not need it.
                    let _ = empty_tx.try_send(block);
                }
                Ok(out)
            },
        );
        let writer = match writer {
            Ok(w) => w,
            // No thread: the whole file is written by `finish` (the file was moved into the
            // closure that failed to start, so reopen it there).
            Err(_) => return,
        };
        self.active = Some(Active {
            format,
            sent: 0,
            spare: (0..BUFFERS)
                .map(|_| Vec::with_capacity(MAX_BLOCK_ROWS * width))
                .collect(),
            full,
            empty,
            dead: false,
            writer,
        });
    }

    /// After each recorded row: hands the rows not yet handed over to the writer thread when
    /// there are enough of them and a buffer is free. Never blocks, never allocates.
    #[inline]
    pub(crate) fn offer(&mut self, data: &[f64]) {
        let Some(a) = &mut self.active else {
            return;
        };
        let rows = data.len() / a.format.width;
        if a.dead || rows - a.sent < MIN_BLOCK_ROWS {
            return;
        }
        a.hand_over(data, rows);
    }

    /// Rows handed to the writer thread so far (the rest is formatted by `finish`).
    pub fn rows_streamed(&self) -> usize {
        self.active.as_ref().map_or(0, |a| a.sent)
    }

    /// Completes the file with the rows of `rec` not yet written, and closes it. Rows are
    /// those of the run that fed the stream (or all of `rec` if no run did).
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
            sent,
            full,
            writer,
            ..
        } = a;
        // No more blocks: the thread writes those it has and returns the file.
        drop(full);
        let width = format.width;
        let rows = rec.data.len() / width;
        let rest = &rec.data[sent.min(rows) * width..rows * width];
        // A round at a time: a block per rayon worker formatted in parallel into buffers kept
        // from round to round, then written in order. Fresh buffers for the whole rest cost a
        // page fault per 4 KiB they grew into (with the recorder's, ~15 % of a `--no-plots`
        // run under perf). The first round is formatted while the thread drains its queue.
        let parts = rayon::current_num_threads().max(1);
        let mut texts: Vec<CsvText> = (0..parts)
            .map(|_| CsvText::for_rows(TAIL_BLOCK_ROWS, width))
            .collect();
        let mut rounds = rest.chunks(parts * TAIL_BLOCK_ROWS * width);
        let format_round = |texts: &mut Vec<CsvText>, round: &[f64]| {
            use rayon::prelude::*;
            texts
                .par_iter_mut()
                .zip(round.par_chunks(TAIL_BLOCK_ROWS * width))
                .for_each(|(text, block)| {
                    text.clear();
                    format.format_rows(text, block);
                });
            round.len().div_ceil(TAIL_BLOCK_ROWS * width)
        };
        let mut filled = rounds.next().map_or(0, |r| format_round(&mut texts, r));
        let mut out = writer
            .join()
            .map_err(|_| err("the CSV writer thread panicked".into()))?
            .map_err(|e| err(e.to_string()))?;
        loop {
            for text in &texts[..filled] {
                out.write_all(text.as_bytes())
                    .map_err(|e| err(e.to_string()))?;
            }
            match rounds.next() {
                Some(round) => filled = format_round(&mut texts, round),
                None => break,
            }
        }
        out.flush().map_err(|e| err(e.to_string()))?;
        Ok(self.path)
    }
}

impl Active {
    /// Copies rows `sent..` (at most a buffer's worth) into a free buffer and hands it over.
    fn hand_over(&mut self, data: &[f64], rows: usize) {
        let mut buf = match self.spare.pop() {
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
        match self.full.try_send(buf) {
            Ok(()) => self.sent = end,
            Err(_) => self.dead = true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rows_left_at_the_end_are_written_in_rounds_as_after_the_run() {
        // Several rounds of blocks and a short last one, after a block streamed during "the run".
        let rows = 5 * TAIL_BLOCK_ROWS + 17;
        let mut rec = Recorder::new(1, &[], false, rows, true);
        // Distinct values over many magnitudes (the formatting itself is tested elsewhere).
        rec.data = (0..rec.width * rows)
            .map(|i| (i as f64 * 0.37 - 1e3) * 1.1_f64.powi(i as i32 % 40))
            .collect();
        let dir = std::env::temp_dir().join(format!("frenet-csv-rounds-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("timeseries.csv");
        let mut stream = CsvStream::create(&path).unwrap();
        stream.begin(rec.names());
        stream.offer(&rec.data[..rec.width * 600]);
        assert_eq!(stream.rows_streamed(), 600);
        stream.finish(&rec).unwrap();
        let mut expected = Vec::new();
        crate::output::write_timeseries_csv(&mut expected, &rec).unwrap();
        let written = std::fs::read(&path).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(written == expected, "the streamed file differs");
    }
}
