//! The live log: rows of f64 handed from the loop to a writer thread through a bounded queue,
//! so the loop never blocks on I/O and never allocates. A pool of `capacity` rows is allocated
//! up front; the loop takes a free row, fills it and passes it on, the writer writes it and
//! gives it back. When no row is free (the writer has fallen `capacity` rows behind) the tick's
//! row is dropped and counted, and the loop trips `log-overflow` (so the log is complete up to
//! the trip; rows of the stop that still find no free row are counted too). Dropping the
//! [`LogQueue`] ends the writer after it has written every row queued: [`LogWriter::finish`]
//! waits for that, appends the trailer and flushes.
//!
//! Format: the CSV `frenet compare` reads (docs/compare.md). A row with a non-finite number (the
//! tick whose state or command tripped `non-finite-*`) is written as a comment line
//! `# non-finite row: …` so that the file stays readable by compare and nothing is hidden.

use std::io::Write;
use std::sync::mpsc::{Receiver, SyncSender, TryRecvError, sync_channel};
use std::thread::JoinHandle;

/// The loop's end of the queue.
#[derive(Debug)]
pub struct LogQueue {
    free: Receiver<Box<[f64]>>,
    full: SyncSender<Box<[f64]>>,
    width: usize,
    /// Rows dropped because the queue was full.
    pub dropped: u64,
}

/// The writer thread.
#[derive(Debug)]
pub struct LogWriter<W: Write + Send + 'static> {
    handle: JoinHandle<std::io::Result<W>>,
}

/// A queue of `capacity` rows of `width` numbers to a writer thread that writes the header
/// line `columns` joined by commas, then each row, into `out`.
pub fn log_channel<W: Write + Send + 'static>(
    mut out: W,
    columns: &[String],
    capacity: usize,
) -> std::io::Result<(LogQueue, LogWriter<W>)> {
    let width = columns.len();
    let capacity = capacity.max(1);
    let (free_tx, free_rx) = sync_channel::<Box<[f64]>>(capacity);
    let (full_tx, full_rx) = sync_channel::<Box<[f64]>>(capacity);
    for _ in 0..capacity {
        free_tx
            .send(vec![0.0; width].into_boxed_slice())
            .expect("the pool fits its channel");
    }
    writeln!(out, "{}", columns.join(","))?;
    let handle = std::thread::Builder::new()
        .name("frenet-log".into())
        .spawn(move || {
            for row in full_rx {
                write_row(&mut out, &row)?;
                // The loop may have ended and dropped its end: then the row is not needed.
                let _ = free_tx.send(row);
            }
            out.flush()?;
            Ok(out)
        })?;
    Ok((
        LogQueue {
            free: free_rx,
            full: full_tx,
            width,
            dropped: 0,
        },
        LogWriter { handle },
    ))
}

fn write_row(out: &mut impl Write, row: &[f64]) -> std::io::Result<()> {
    if !row.iter().all(|v| v.is_finite()) {
        write!(out, "# non-finite row: ")?;
    }
    for (j, v) in row.iter().enumerate() {
        if j > 0 {
            out.write_all(b",")?;
        }
        write!(out, "{v}")?;
    }
    out.write_all(b"\n")
}

impl LogQueue {
    /// Numbers per row.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Queues one row filled by `fill`; false (and the row counted in `dropped`) when no row
    /// is free. Never blocks, never allocates.
    pub fn push(&mut self, fill: impl FnOnce(&mut [f64])) -> bool {
        match self.free.try_recv() {
            Ok(mut row) => {
                fill(&mut row);
                // The full channel holds as many rows as the pool: never full here. Failing
                // means the writer died (an I/O error, reported by `finish`).
                if self.full.try_send(row).is_err() {
                    self.dropped += 1;
                    return false;
                }
                true
            }
            Err(TryRecvError::Empty | TryRecvError::Disconnected) => {
                self.dropped += 1;
                false
            }
        }
    }
}

impl<W: Write + Send + 'static> LogWriter<W> {
    /// Waits for every queued row to be written (the queue must have been dropped), writes
    /// `trailer` (comment lines) and flushes.
    pub fn finish(self, trailer: &str) -> std::io::Result<W> {
        let mut out = self
            .handle
            .join()
            .map_err(|_| std::io::Error::other("the log writer thread panicked"))??;
        out.write_all(trailer.as_bytes())?;
        out.flush()?;
        Ok(out)
    }
}
