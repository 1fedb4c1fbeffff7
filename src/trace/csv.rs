//! `trace.csv`: a [`Trace`] as text, formatted in blocks of rows — on two threads for a long
//! trace, written in order by the caller's thread.

use super::{float_text, ContactChannels, Trace, COLUMNS};
use std::io::Write;
use std::ops::Range;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc::sync_channel;
use std::sync::Mutex;

/// Rows per block: about 56 KiB of text for the 27 columns of a trace without contacts, large
/// enough that one `write` per block costs little, small enough to stay in cache.
const BLOCK_ROWS: usize = 256;

/// A trace shorter than this many blocks is formatted on the caller's thread alone (a second
/// thread costs tens of microseconds to start).
const PARALLEL_MIN_BLOCKS: usize = 8;

/// What every block needs to know: the contact channels (when they match the samples) and the
/// longest text a row can have.
struct Layout<'a> {
    contact: Option<&'a ContactChannels>,
    columns: usize,
    row_max: usize,
}

/// The last text written in a column of this block: its value's bits, where, and how long
/// (0: none to reuse, or longer than [`Above::MAX`]).
#[derive(Debug, Clone, Copy, Default)]
struct Above {
    bits: u32,
    at: usize,
    len: usize,
}

impl Above {
    /// The longest text reused: copied as one fixed-size move (the room after each cell is
    /// `float_text::MAX_LEN`, larger).
    const MAX: usize = 16;
}

impl Trace {
    /// Writes the trace as CSV (header of `name_unit` columns; values as the shortest text of
    /// their f32 rounding, so files are compact and byte-identical for identical traces).
    ///
    /// A contact-ratchet trace has more columns after these: `loaded_beams`,
    /// `tunnelling_events`, `max_overlap_mm`, `e_ratchet_friction_uj`, then per beam `i`
    /// `beam{i}_deflection_deg`, `beam{i}_force_mn` (the resultant on its tip) and
    /// `beam{i}_contact`.
    ///
    /// Rows are formatted in blocks of 256 and each block is handed to `w` in one `write_all`
    /// (a `BufWriter` passes writes that large straight through), the numbers by
    /// `float_text::write_f32`: the text of `{}` without `fmt`'s machinery; a cell whose value has
    /// the bits of the one above it is copied from there. For a trace of 2048 rows or more, on
    /// a machine with more than one processor, two helper threads format the blocks while this
    /// one writes them, in order: the bytes are the same either way (tested).
    pub fn write_csv(&self, w: impl Write) -> std::io::Result<()> {
        // Only a long trace asks how many processors there are (it reads cgroup files).
        let parallel = self.samples.len() >= PARALLEL_MIN_BLOCKS * BLOCK_ROWS
            && std::thread::available_parallelism().is_ok_and(|n| n.get() > 1);
        self.write_csv_with(w, parallel)
    }

    /// Every column of this trace's CSV, in order: the [`COLUMNS`], then a contact trace's own
    /// (see [`Self::write_csv`]).
    #[must_use]
    pub fn column_names(&self) -> Vec<String> {
        let mut names: Vec<String> = COLUMNS.iter().map(|c| c.header.to_string()).collect();
        if let Some(c) = self.csv_contact() {
            names.extend(c.headers());
        }
        names
    }

    /// The values of the CSV column `name` over the samples, as doubles in the column's unit
    /// (the CSV holds their f32 rounding); `None` for a name that is not one of
    /// [`Self::column_names`].
    #[must_use]
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        if let Some(c) = COLUMNS.iter().find(|c| c.header == name) {
            return Some(self.samples.iter().map(|s| (c.get)(s)).collect());
        }
        let contact = self.csv_contact()?;
        let j = contact.headers().iter().position(|h| h == name)?;
        Some(
            (0..self.samples.len())
                .map(|k| contact.value(k, j))
                .collect(),
        )
    }

    /// The contact channels, when they are the CSV's (one set per sample).
    fn csv_contact(&self) -> Option<&ContactChannels> {
        self.contact
            .as_ref()
            .filter(|c| c.samples.len() == self.samples.len())
    }

    /// [`Self::write_csv`], with the second thread allowed or not.
    pub(crate) fn write_csv_with(&self, mut w: impl Write, parallel: bool) -> std::io::Result<()> {
        let contact = self.csv_contact();
        let header = self.column_names();
        writeln!(w, "{}", header.join(","))?;
        let columns = header.len();
        let layout = Layout {
            contact,
            columns,
            row_max: columns * (float_text::MAX_LEN + 1),
        };
        let rows = self.samples.len();
        let blocks = rows.div_ceil(BLOCK_ROWS);
        let block = |k: usize| k * BLOCK_ROWS..((k + 1) * BLOCK_ROWS).min(rows);
        if !parallel || blocks < PARALLEL_MIN_BLOCKS {
            let mut text = Vec::new();
            for k in 0..blocks {
                let len = self.format_rows(&layout, block(k), &mut text);
                w.write_all(&text[..len])?;
            }
            return Ok(());
        }
        // Two helpers format blocks, each taking the next unclaimed one, into buffers from a
        // fixed pool; this thread writes them in order and returns each buffer to the pool, so
        // at most `BUFFERS` blocks are ever held. A claimed block always has its buffer, so the
        // next block to write is always being formatted. Either side stopping (an error, the
        // end) closes its channels, and that stops the others.
        const HELPERS: usize = 2;
        const BUFFERS: usize = 6;
        let next = AtomicUsize::new(0);
        let (done_tx, done_rx) = sync_channel::<(usize, Vec<u8>, usize)>(BUFFERS);
        let (free_tx, free_rx) = sync_channel::<Vec<u8>>(BUFFERS);
        for _ in 0..BUFFERS {
            free_tx.send(Vec::new()).expect("the receiver is alive");
        }
        let free_rx = Mutex::new(free_rx);
        std::thread::scope(|scope| {
            // Owned by this closure, so that returning early (an error) closes them.
            let (done_rx, free_tx) = (done_rx, free_tx);
            let (layout, next, free_rx) = (&layout, &next, &free_rx);
            for _ in 0..HELPERS {
                let done_tx = done_tx.clone();
                scope.spawn(move || loop {
                    let taken = free_rx.lock().map(|rx| rx.recv());
                    let Ok(Ok(mut text)) = taken else { return };
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    if k >= blocks {
                        return;
                    }
                    let len = self.format_rows(layout, block(k), &mut text);
                    if done_tx.send((k, text, len)).is_err() {
                        return;
                    }
                });
            }
            drop(done_tx);
            let mut waiting = std::collections::BTreeMap::new();
            for k in 0..blocks {
                let (text, len) = loop {
                    if let Some(done) = waiting.remove(&k) {
                        break done;
                    }
                    let (j, text, len) = done_rx.recv().map_err(|_| {
                        std::io::Error::other("the threads formatting trace.csv stopped early")
                    })?;
                    waiting.insert(j, (text, len));
                };
                w.write_all(&text[..len])?;
                // The helpers may have finished: then nobody needs the buffer back.
                let _ = free_tx.send(text);
            }
            Ok(())
        })
    }

    /// Formats the rows `rows` into the start of `text`, replacing what it held; returns the
    /// length of their text.
    fn format_rows(&self, layout: &Layout, rows: Range<usize>, text: &mut Vec<u8>) -> usize {
        // Room for the longest rows there could be; grown once, never cleared: every byte kept
        // is written below.
        let room = rows.len() * layout.row_max;
        if text.len() < room {
            text.resize(room, 0);
        }
        // A value with the same bits as the cell above it has the same text: copied from
        // there (a fifth of a reduced trace's cells: the ratchet flag, the supply, the counts).
        let mut above = vec![Above::default(); layout.columns];
        let mut len = 0;
        let mut cell = |text: &mut [u8], len: &mut usize, column: usize, v: f32| {
            if column > 0 {
                text[*len] = b',';
                *len += 1;
            }
            let a = &mut above[column];
            let bits = v.to_bits();
            if a.len > 0 && a.bits == bits {
                let copy: [u8; Above::MAX] =
                    text[a.at..a.at + Above::MAX].try_into().expect("MAX bytes");
                text[*len..*len + Above::MAX].copy_from_slice(&copy);
                a.at = *len;
                *len += a.len;
                return;
            }
            let out = (&mut text[*len..*len + float_text::MAX_LEN])
                .try_into()
                .expect("MAX_LEN bytes");
            let n = float_text::write_f32(out, v);
            *a = Above {
                bits,
                at: *len,
                len: if n <= Above::MAX { n } else { 0 },
            };
            *len += n;
        };
        for k in rows {
            let s = &self.samples[k];
            for (i, c) in COLUMNS.iter().enumerate() {
                cell(text, &mut len, i, (c.get)(s) as f32);
            }
            if let Some(c) = layout.contact {
                for j in 0..layout.columns - COLUMNS.len() {
                    cell(text, &mut len, COLUMNS.len() + j, c.value(k, j) as f32);
                }
            }
            text[len] = b'\n';
            len += 1;
        }
        len
    }
}

#[cfg(test)]
mod tests {
    use crate::trace::{ModelKind, Sample, Trace};

    fn trace(rows: usize) -> Trace {
        Trace {
            model: ModelKind::Reduced,
            provenance: Default::default(),
            drive_frequency_hz: 500.0,
            samples: (0..rows)
                .map(|i| {
                    let x = i as f64;
                    Sample {
                        t: 0.1 * x,
                        theta_coil: (0.37 * x).sin(),
                        omega_wing: 1e-7 * x * x,
                        current: -x / 3.0,
                        e_in: 1e9 / (x + 1.0),
                        // Repeated values of every length the copy from above handles, and
                        // longer: a flag, a supply, long and short texts, -0.
                        engaged: f64::from(u8::from(i % 7 < 3)),
                        v_s: if i % 5 < 2 { 2.75 } else { -2.75 },
                        lift: [1.0 / 3.0, 1e-30, -0.0][(i / 4) % 3],
                        e_ratchet: [123456.79, 7e-45, 0.1][(i / 3) % 3],
                        ..Sample::default()
                    }
                })
                .collect(),
            contact: None,
            flight: None,
        }
    }

    /// Two threads write the same bytes as one, for traces around every block boundary and
    /// the parallel threshold, and an empty one.
    #[test]
    fn two_threads_write_the_same_bytes_as_one() {
        let b = super::BLOCK_ROWS;
        for rows in [
            0,
            1,
            b - 1,
            b,
            8 * b - 1,
            8 * b,
            8 * b + 1,
            9 * b,
            20 * b + 7,
        ] {
            let t = trace(rows);
            let (mut one, mut two) = (Vec::new(), Vec::new());
            t.write_csv_with(&mut one, false).unwrap();
            t.write_csv_with(&mut two, true).unwrap();
            assert_eq!(one, two, "{rows} rows");
            assert_eq!(one.iter().filter(|&&c| c == b'\n').count(), rows + 1);
        }
    }

    /// Every cell is std's `{}` of its f32 (the cells copied from the row above too), every
    /// row in order.
    #[test]
    fn cells_are_the_text_of_their_f32() {
        use crate::trace::COLUMNS;
        let t = trace(10 * super::BLOCK_ROWS + 3);
        let mut expected = COLUMNS
            .iter()
            .map(|c| c.header)
            .collect::<Vec<_>>()
            .join(",");
        expected.push('\n');
        for s in &t.samples {
            let row: Vec<String> = COLUMNS
                .iter()
                .map(|c| format!("{}", (c.get)(s) as f32))
                .collect();
            expected.push_str(&row.join(","));
            expected.push('\n');
        }
        let mut got = Vec::new();
        t.write_csv(&mut got).unwrap();
        assert_eq!(String::from_utf8(got).unwrap(), expected);
    }

    /// A writer that fails part-way stops both threads with its error.
    #[test]
    fn a_failing_writer_stops_both_threads() {
        struct FailAfter(usize);
        impl std::io::Write for FailAfter {
            fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
                if self.0 == 0 {
                    return Err(std::io::Error::other("disk full"));
                }
                self.0 -= 1;
                Ok(buf.len())
            }
            fn flush(&mut self) -> std::io::Result<()> {
                Ok(())
            }
        }
        let t = trace(40 * super::BLOCK_ROWS);
        for after in [0, 1, 2, 3, 10, 39] {
            let e = t.write_csv_with(FailAfter(after), true).unwrap_err();
            assert_eq!(e.to_string(), "disk full");
        }
    }
}
