//! The live log: rows of f64 handed from the loop to a writer thread through a bounded queue,
//! so the loop never blocks on I/O and never allocates. A pool of `capacity` rows is allocated
//! up front; the loop takes a free row, fills it and passes it on, the writer writes it and
//! gives it back. When no row is free (the writer has fallen `capacity` rows behind) the tick's
//! row is dropped and counted, and the loop trips `log-overflow` (so the log is complete up to
//! the trip; rows of the stop that still find no free row are counted too). Dropping the
//! [`LogQueue`] ends the writer after it has written every row queued: [`LogWriter::finish`]
//! waits for that, appends the trailer and flushes.
//!
//! Format: the CSV `frenet compare` reads (docs/compare.md). A tick that sent no command is
//! written as a comment line that says why ([`RowNote`]): `# no state yet, no command sent: …`
//! before the first state packet, `# no command sent (REASON; no usable state, the arm's hold): …`
//! when a stop began without a state it could use (stale, or non-finite). Any other row with a
//! non-finite number is written as `# non-finite row: …`. So the file stays readable by compare
//! and nothing is hidden; [`commented_row`] reads such a line back.

use std::io::Write;
use std::sync::mpsc::{Receiver, SyncSender, TryRecvError, sync_channel};
use std::thread::JoinHandle;

use crate::guards::StopReason;

/// Why a row is written as a comment line (the loop sets it; the writer writes it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RowNote {
    /// No state packet had arrived yet: q, q̇, τ are zeros and nothing was sent (u is NaN).
    NoStateYet,
    /// The stop began (for this reason) without a usable state: nothing was sent (u is NaN)
    /// and the arm went to its hold at once; q, q̇, τ are those of the last packet received.
    NoCommand(StopReason),
}

const NO_STATE_YET: &str = "# no state yet, no command sent: ";
const NON_FINITE: &str = "# non-finite row: ";

/// The numbers of a row the writer wrote as a comment line (a [`RowNote`] or a non-finite
/// row), None for any other line.
pub fn commented_row(line: &str) -> Option<&str> {
    if let Some(r) = line
        .strip_prefix(NO_STATE_YET)
        .or_else(|| line.strip_prefix(NON_FINITE))
    {
        return Some(r);
    }
    let r = line.strip_prefix("# no command sent (")?;
    r.split_once("; no usable state, the arm's hold): ")
        .map(|(_, v)| v)
}

/// A row of the pool: its numbers and its note.
#[derive(Debug)]
struct Row {
    v: Box<[f64]>,
    note: Option<RowNote>,
}

/// The loop's end of the queue.
#[derive(Debug)]
pub struct LogQueue {
    free: Receiver<Row>,
    full: SyncSender<Row>,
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
    let (free_tx, free_rx) = sync_channel::<Row>(capacity);
    let (full_tx, full_rx) = sync_channel::<Row>(capacity);
    for _ in 0..capacity {
        free_tx
            .send(Row {
                v: vec![0.0; width].into_boxed_slice(),
                note: None,
            })
            .expect("the pool fits its channel");
    }
    writeln!(out, "{}", columns.join(","))?;
    let handle = std::thread::Builder::new()
        .name("frenet-log".into())
        .spawn(move || {
            for row in full_rx {
                write_row(&mut out, &row.v, row.note)?;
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

fn write_row(out: &mut impl Write, row: &[f64], note: Option<RowNote>) -> std::io::Result<()> {
    match note {
        Some(RowNote::NoStateYet) => out.write_all(NO_STATE_YET.as_bytes())?,
        Some(RowNote::NoCommand(r)) => write!(
            out,
            "# no command sent ({r}; no usable state, the arm's hold): "
        )?,
        None if !row.iter().all(|v| v.is_finite()) => out.write_all(NON_FINITE.as_bytes())?,
        None => {}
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
        self.push_noted(None, fill)
    }

    /// [`LogQueue::push`] of a row the writer writes as a comment line saying `note`.
    pub fn push_noted(&mut self, note: Option<RowNote>, fill: impl FnOnce(&mut [f64])) -> bool {
        match self.free.try_recv() {
            Ok(mut row) => {
                fill(&mut row.v);
                row.note = note;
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
