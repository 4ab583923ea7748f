//! The CSV text of recorded rows (docs/outputs.md): each value in its shortest round-trip form,
//! assembled as bytes straight into a reused buffer, without `core::fmt` per value and without
//! a per-row line copied through (issue 17).

/// Bytes reserved per value: the paper case averages 20.4 (a full 17-digit value with its
/// sign and comma is 23), and a buffer that has to grow copies itself and faults in twice
/// the pages.
const TEXT_PER_VALUE: usize = 24;

/// The longest text of one value (zmij's buffer: `-2.2250738585072014e-308`) and its comma.
const VALUE_MAX: usize = 25;

/// Text being assembled: the bytes `0..len` are the text, those after it scratch that was
/// zeroed once and is written over in place (a row is written where it goes, then its length
/// taken). Kept from block to block, it is zeroed and faulted in only as far as it ever grew.
#[derive(Clone, Debug, Default)]
pub(crate) struct CsvText {
    buf: Vec<u8>,
    len: usize,
}

impl CsvText {
    /// Room for `rows` rows of `width` values of typical length before the first growth
    /// (nothing touched yet).
    pub(crate) fn for_rows(rows: usize, width: usize) -> Self {
        CsvText {
            buf: Vec::with_capacity((rows * TEXT_PER_VALUE + VALUE_MAX) * width),
            len: 0,
        }
    }

    /// The text.
    pub(crate) fn as_bytes(&self) -> &[u8] {
        &self.buf[..self.len]
    }

    /// Empties the text; the buffer stays.
    pub(crate) fn clear(&mut self) {
        self.len = 0;
    }

    /// The scratch from the end of the text on, at least `room` bytes of it.
    fn room(&mut self, room: usize) -> &mut [u8] {
        let need = self.len + room;
        if self.buf.len() < need {
            // Only the bytes never used before are zeroed (the capacity doubles as a Vec's).
            self.buf.resize(need, 0);
        }
        &mut self.buf[self.len..]
    }
}

/// How rows of the recorder are written as CSV text: their width, and the columns that
/// usually repeat an earlier one of the same row (`u_appliedN` is `uN` unless an effect of the
/// plant changed it): when the bits are equal, the text already written for that column is
/// copied instead of being formatted again (the bytes are the same; 7 of the paper case's 69
/// columns).
#[derive(Clone, Debug)]
pub(crate) struct RowFormat {
    pub(crate) width: usize,
    /// The row's columns in order, as stretches: most columns only need formatting, so
    /// they are runs with nothing to check per value.
    stretches: Vec<Stretch>,
    /// Sources of copies: where their text is kept while the row is written.
    slots: usize,
}

/// Consecutive columns of a row, written alike.
#[derive(Clone, Debug, PartialEq)]
enum Stretch {
    /// Columns formatted one after the other.
    Plain(std::ops::Range<usize>),
    /// A column a later one may copy: where its text is goes into span `slot`.
    Source { column: usize, slot: usize },
    /// A column usually equal to an earlier `source` (its text in span `slot`): the text is
    /// copied when the bits are equal.
    Copy {
        column: usize,
        source: usize,
        slot: usize,
    },
}

impl RowFormat {
    pub(crate) fn new(names: &[String]) -> Self {
        let copy_of: Vec<Option<usize>> = names
            .iter()
            .enumerate()
            .map(|(j, name)| {
                let joint = name.strip_prefix("u_applied")?;
                let source = format!("u{joint}");
                names[..j].iter().position(|n| *n == source)
            })
            .collect();
        let mut slot_of = vec![None; names.len()];
        let mut slots = 0;
        for &k in copy_of.iter().flatten() {
            if slot_of[k].is_none() {
                slot_of[k] = Some(slots);
                slots += 1;
            }
        }
        let mut stretches: Vec<Stretch> = Vec::new();
        for j in 0..names.len() {
            let stretch = match (copy_of[j], slot_of[j]) {
                (Some(source), _) => Stretch::Copy {
                    column: j,
                    source,
                    slot: slot_of[source].expect("every source has a slot"),
                },
                (None, Some(slot)) => Stretch::Source { column: j, slot },
                (None, None) => match stretches.last_mut() {
                    Some(Stretch::Plain(r)) => {
                        r.end = j + 1;
                        continue;
                    }
                    _ => Stretch::Plain(j..j + 1),
                },
            };
            stretches.push(stretch);
        }
        RowFormat {
            width: names.len().max(1),
            stretches,
            slots,
        }
    }

    /// Appends the CSV text of whole rows (`width` values each) to `out`.
    pub(crate) fn format_rows(&self, out: &mut CsvText, rows: &[f64]) {
        let width = self.width;
        let row_max = width * VALUE_MAX;
        let mut text = zmij::Buffer::new();
        // Where each source column's text starts and ends in the row.
        let mut spans = vec![(0_usize, 0_usize); self.slots];
        for row in rows.chunks_exact(width) {
            // The row is written in place after the text (room for the longest row, so no
            // capacity check per value), then the text extended over it.
            let line = out.room(row_max);
            let mut pos = 0;
            for stretch in &self.stretches {
                match *stretch {
                    Stretch::Plain(ref columns) => {
                        for &v in &row[columns.clone()] {
                            pos = put_shortest(line, pos, &mut text, v);
                            line[pos] = b',';
                            pos += 1;
                        }
                    }
                    Stretch::Source { column, slot } => {
                        let start = pos;
                        pos = put_shortest(line, pos, &mut text, row[column]);
                        spans[slot] = (start, pos);
                        line[pos] = b',';
                        pos += 1;
                    }
                    Stretch::Copy {
                        column,
                        source,
                        slot,
                    } => {
                        let v = row[column];
                        if row[source].to_bits() == v.to_bits() {
                            let (a, b) = spans[slot];
                            let (done, rest) = line.split_at_mut(pos);
                            copy_short(rest, &done[a..b]);
                            pos += b - a;
                        } else {
                            pos = put_shortest(line, pos, &mut text, v);
                        }
                        line[pos] = b',';
                        pos += 1;
                    }
                }
            }
            line[pos - 1] = b'\n';
            out.len += pos;
        }
    }
}

/// Writes the shortest text that parses back to `v` (NaN and ±inf as `NaN`, `inf`, `-inf`) into
/// `line` at `pos` (with room for [`VALUE_MAX`] bytes there); returns the end.
#[inline(always)]
fn put_shortest(line: &mut [u8], pos: usize, text: &mut zmij::Buffer, v: f64) -> usize {
    let s = text.format(v).as_bytes();
    let s = s.strip_suffix(b".0").unwrap_or(s);
    // zmij writes a positive exponent (|v| >= 1e16) with its sign, ryu (the files before) not.
    if v.abs() >= 1e16
        && let Some(plus) = s.iter().position(|&b| b == b'+')
    {
        let (head, tail) = (&s[..plus], &s[plus + 1..]);
        line[pos..pos + head.len()].copy_from_slice(head);
        line[pos + head.len()..pos + head.len() + tail.len()].copy_from_slice(tail);
        pos + head.len() + tail.len()
    } else {
        copy_short(&mut line[pos..], s);
        pos + s.len()
    }
}

/// dst[..src.len()] = src for a value's text (at most 24 bytes), as up to three overlapping
/// words instead of a call to memmove per value (its dispatch cost about as much as
/// the copy: ~3 % of a `--no-plots` run under perf).
#[inline(always)]
fn copy_short(dst: &mut [u8], src: &[u8]) {
    let n = src.len();
    // One bounds check; every index below is then < n.
    let dst = &mut dst[..n];
    let word = |s: &[u8], at: usize| u64::from_ne_bytes(s[at..at + 8].try_into().unwrap());
    let put = |d: &mut [u8], at: usize, w: u64| d[at..at + 8].copy_from_slice(&w.to_ne_bytes());
    match n {
        16..=24 => {
            let (first, middle, last) = (word(src, 0), word(src, 8), word(src, n - 8));
            put(dst, 0, first);
            put(dst, 8, middle);
            put(dst, n - 8, last);
        }
        8..=15 => {
            let (first, last) = (word(src, 0), word(src, n - 8));
            put(dst, 0, first);
            put(dst, n - 8, last);
        }
        4..=7 => {
            let half = |s: &[u8], at: usize| u32::from_ne_bytes(s[at..at + 4].try_into().unwrap());
            let (first, last) = (half(src, 0), half(src, n - 4));
            dst[..4].copy_from_slice(&first.to_ne_bytes());
            dst[n - 4..].copy_from_slice(&last.to_ne_bytes());
        }
        // The first, the middle and the last byte (some of them the same).
        1..=3 => (dst[0], dst[n / 2], dst[n - 1]) = (src[0], src[n / 2], src[n - 1]),
        _ => dst.copy_from_slice(src),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_copies_are_exact_for_every_length() {
        let src: Vec<u8> = (1..=30).collect();
        for n in 0..=30 {
            let mut dst = vec![0_u8; 40];
            copy_short(&mut dst, &src[..n]);
            assert_eq!(&dst[..n], &src[..n], "length {n}");
            assert!(
                dst[n..].iter().all(|&b| b == 0),
                "length {n} wrote past its end"
            );
        }
    }

    #[test]
    fn columns_become_plain_runs_sources_and_copies() {
        let names: Vec<String> = ["t", "u1", "u2", "x", "y", "u_applied1", "u_applied2", "z"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let f = RowFormat::new(&names);
        assert_eq!(f.slots, 2);
        assert_eq!(
            f.stretches,
            [
                Stretch::Plain(0..1),
                Stretch::Source { column: 1, slot: 0 },
                Stretch::Source { column: 2, slot: 1 },
                Stretch::Plain(3..5),
                Stretch::Copy {
                    column: 5,
                    source: 1,
                    slot: 0
                },
                Stretch::Copy {
                    column: 6,
                    source: 2,
                    slot: 1
                },
                Stretch::Plain(7..8),
            ]
        );
        let mut text = CsvText::for_rows(1, f.width);
        f.format_rows(&mut text, &[0.5, 1.25, -3.0, 4.0, 5.0, 1.25, 3.0, 6.0]);
        assert_eq!(text.as_bytes(), b"0.5,1.25,-3,4,5,1.25,3,6\n");
    }

    #[test]
    fn text_grows_keeps_what_it_holds_and_clears_to_empty() {
        let format = RowFormat::new(&["a".into(), "u1".into(), "u_applied1".into()]);
        let mut text = CsvText::for_rows(0, 1);
        format.format_rows(&mut text, &[1.5, -2.0, -2.0, 1e-300, 3.0, 4.0]);
        assert_eq!(text.as_bytes(), b"1.5,-2,-2\n1e-300,3,4\n");
        format.format_rows(&mut text, &[0.1, 0.0, -0.0]);
        assert_eq!(text.as_bytes(), b"1.5,-2,-2\n1e-300,3,4\n0.1,0,-0\n");
        text.clear();
        format.format_rows(&mut text, &[f64::NAN, f64::INFINITY, 1e300]);
        assert_eq!(text.as_bytes(), b"NaN,inf,1e300\n");
    }
}
