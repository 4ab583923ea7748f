//! What is written is what was recorded: timeseries.csv read back with Rust's own float parser,
//! and timeseries.parquet read back, give the recorder's values bit for bit, for a real run (2 s
//! of the paper case) and for the awkward doubles (signed zeros, subnormals, the extremes, NaN
//! and ±inf).

mod common;

use frenet_sim::output::{
    TimeseriesFormat, write_timeseries, write_timeseries_csv, write_timeseries_csv_in_parts,
};
use frenet_sim::parquet_columns::read_columns;
use frenet_sim::recorder::Recorder;
use frenet_sim::simulate;

/// Parses CSV text written by `write_timeseries_csv`: the header and the values row-major.
fn parse(text: &str) -> (Vec<String>, Vec<f64>) {
    let mut lines = text.lines();
    let names = lines.next().unwrap().split(',').map(String::from).collect();
    let values = lines
        .flat_map(|l| l.split(','))
        .map(|f| {
            f.parse::<f64>()
                .unwrap_or_else(|_| panic!("not a number: {f}"))
        })
        .collect();
    (names, values)
}

fn assert_bits_equal(read: &[f64], recorded: &[f64]) {
    assert_eq!(read.len(), recorded.len());
    for (k, (a, b)) in read.iter().zip(recorded).enumerate() {
        assert_eq!(
            a.to_bits(),
            b.to_bits(),
            "value {k}: read {a:e}, recorded {b:e}"
        );
    }
}

#[test]
fn a_run_reads_back_bit_for_bit() {
    let s = common::scenario(&[("duration = 30.0", "duration = 2.0")]);
    let r = simulate(&s, true, &mut |_| {});
    let mut csv = Vec::new();
    write_timeseries_csv(&mut csv, &r.recorder).unwrap();
    let (names, values) = parse(std::str::from_utf8(&csv).unwrap());
    assert_eq!(names, r.recorder.names());
    assert_eq!(values.len(), 2001 * r.recorder.width);
    assert_bits_equal(&values, &r.recorder.data);
}

#[test]
fn awkward_doubles_read_back_bit_for_bit() {
    let awkward = [
        0.0,
        -0.0,
        1.0,
        -30.0,
        0.1,
        1.0 / 3.0,
        1e-7,
        1.5e16,
        123456789012345680.0,
        f64::MIN_POSITIVE,
        f64::MIN_POSITIVE / 3.0, // subnormal
        5e-324,
        f64::MAX,
        f64::MIN,
        f64::EPSILON,
        std::f64::consts::PI,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    let mut rec = Recorder::new(1, &[], false, 2, true);
    // Rows of the recorder's width, cycling through the awkward values.
    let cells = rec.width * awkward.len();
    rec.data = (0..cells).map(|k| awkward[k % awkward.len()]).collect();
    let mut csv = Vec::new();
    write_timeseries_csv(&mut csv, &rec).unwrap();
    let text = std::str::from_utf8(&csv).unwrap();
    let (_, values) = parse(text);
    assert_bits_equal(&values, &rec.data);
    // Integral values without a trailing ".0", the non-finite ones as Rust prints them.
    let first = text.lines().nth(1).unwrap();
    assert!(first.starts_with("0,-0,1,-30,0.1,"), "{first}");
    // A positive exponent without its sign, as the files have always had it.
    assert!(
        first.contains(",1e-7,1.5e16,1.2345678901234568e17,"),
        "{first}"
    );
    // NaN has many bit patterns: the canonical one reads back as itself, as NaN.
    rec.data = vec![f64::NAN; rec.width];
    let mut csv = Vec::new();
    write_timeseries_csv(&mut csv, &rec).unwrap();
    let (_, values) = parse(std::str::from_utf8(&csv).unwrap());
    assert!(values.iter().all(|v| v.is_nan()));
}

#[test]
fn the_csv_is_the_same_in_any_number_of_parts() {
    // 5000 rows of doubles spread over the exponents (a fixed LCG of bit patterns, finite).
    let mut rec = Recorder::new(1, &[], false, 5000, true);
    let mut x: u64 = 0x2545_f491_4f6c_dd1d;
    rec.data = (0..rec.width * 5000)
        .map(|_| {
            x = x
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let v = f64::from_bits(x >> 2 | (x & 1) << 63);
            if v.is_finite() { v } else { 0.5 }
        })
        .collect();
    let write = |parts| {
        let mut csv = Vec::new();
        write_timeseries_csv_in_parts(&mut csv, &rec, parts).unwrap();
        csv
    };
    let one = write(1);
    let (names, values) = parse(std::str::from_utf8(&one).unwrap());
    assert_eq!(names, rec.names());
    assert_bits_equal(&values, &rec.data);
    for parts in [2, 3, 7, 5001] {
        assert!(write(parts) == one, "{parts} parts differ from one");
    }
    let mut csv = Vec::new();
    write_timeseries_csv(&mut csv, &rec).unwrap();
    assert!(csv == one);
}

/// Writes `rec` as Parquet into a scratch directory and reads it back, row-major.
fn parquet_round_trip(rec: &Recorder, tag: &str) -> (Vec<String>, Vec<f64>) {
    let dir = std::env::temp_dir().join(format!("frenet-ts-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = write_timeseries(&dir, rec, TimeseriesFormat::Parquet).unwrap();
    assert_eq!(path, dir.join("timeseries.parquet"));
    let (names, cols) = read_columns(&path).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let rows = cols.first().map_or(0, Vec::len);
    assert!(cols.iter().all(|c| c.len() == rows));
    let values = (0..rows)
        .flat_map(|i| cols.iter().map(move |c| c[i]))
        .collect();
    (names, values)
}

#[test]
fn parquet_reads_back_bit_for_bit() {
    let s = common::scenario(&[("duration = 30.0", "duration = 2.0")]);
    let r = simulate(&s, true, &mut |_| {});
    let (names, values) = parquet_round_trip(&r.recorder, "run");
    assert_eq!(names, r.recorder.names());
    assert_bits_equal(&values, &r.recorder.data);
    // Every bit pattern, NaN payloads included: Parquet stores the IEEE bits.
    let mut rec = Recorder::new(1, &[], false, 2, true);
    let patterns = [
        0.0,
        -0.0,
        f64::MIN_POSITIVE / 3.0,
        f64::MAX,
        f64::NEG_INFINITY,
        f64::NAN,
        f64::from_bits(0x7ff8_0000_dead_beef),
        -f64::NAN,
    ];
    let cells = rec.width * patterns.len();
    rec.data = (0..cells).map(|k| patterns[k % patterns.len()]).collect();
    let (_, values) = parquet_round_trip(&rec, "bits");
    assert_bits_equal(&values, &rec.data);
}

#[test]
fn a_parquet_file_of_other_columns_is_refused_by_name() {
    let dir = std::env::temp_dir().join(format!("frenet-ts-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("not-a-timeseries.parquet");
    std::fs::write(&path, b"PAR1 this is not parquet").unwrap();
    let e = read_columns(&path).unwrap_err().to_string();
    assert!(e.starts_with(&path.display().to_string()), "{e}");
    let e = read_columns(&dir.join("missing.parquet"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("missing.parquet") && e.contains("cannot open"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A scratch directory of its own, removed by the caller.
fn scratch(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("frenet-ts-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The runs the CSV streams are tested on: (tag, scenario, whether it stops early). 5001 rows
/// (several full blocks, some queued while the thread is busy, a partial one left), 101 rows
/// (fewer than a block), and a run that ends early (a stop in the middle of a block).
fn stream_cases() -> Vec<(&'static str, frenet_sim::Scenario, bool)> {
    let stop = (
        "step = 0.001",
        "step = 0.001\n[simulation.limits]\nmax_q_dot = 0.3",
    );
    vec![
        (
            "5s",
            common::scenario(&[("duration = 30.0", "duration = 5.0")]),
            false,
        ),
        (
            "short",
            common::scenario(&[("duration = 30.0", "duration = 0.1")]),
            false,
        ),
        (
            "early",
            common::scenario(&[("duration = 30.0", "duration = 2.0"), stop]),
            true,
        ),
    ]
}

#[test]
fn a_csv_written_during_the_run_is_the_one_written_after_it() {
    use frenet_sim::csv_stream::CsvStream;
    let dir = scratch("stream");
    for (tag, s, stop) in stream_cases() {
        let path = dir.join(format!("{tag}.csv"));
        let mut csv = CsvStream::create(&path).unwrap();
        let r = frenet_sim::simulate_streaming(&s, &mut csv, &mut |_| {});
        // The first block goes to a free buffer: handed over whenever there is one.
        if r.recorder.rows() >= 256 {
            assert!(csv.rows_streamed() >= 256, "{tag}: {}", csv.rows_streamed());
        }
        assert_eq!(csv.finish(&r.recorder).unwrap(), path);
        if stop {
            assert!(!r.termination.is_completed(), "{tag}: {}", r.termination);
        }
        let mut after = Vec::new();
        write_timeseries_csv(&mut after, &r.recorder).unwrap();
        let streamed = std::fs::read(&path).unwrap();
        assert!(streamed == after, "{tag}: the streamed file differs");
        let (_, values) = parse(std::str::from_utf8(&streamed).unwrap());
        assert_bits_equal(&values, &r.recorder.data);
    }
    // A stream no run fed is written whole by `finish`.
    let s = common::scenario(&[("duration = 30.0", "duration = 0.5")]);
    let r = simulate(&s, true, &mut |_| {});
    let path = dir.join("unfed.csv");
    CsvStream::create(&path)
        .unwrap()
        .finish(&r.recorder)
        .unwrap();
    let mut after = Vec::new();
    write_timeseries_csv(&mut after, &r.recorder).unwrap();
    assert!(std::fs::read(&path).unwrap() == after);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_file_only_csv_stream_writes_the_rows_a_recorder_would_have_kept() {
    use frenet_sim::csv_stream::CsvStream;
    let dir = scratch("stream-file-only");
    for (tag, s, stop) in stream_cases() {
        let path = dir.join(format!("{tag}.csv"));
        let mut csv = CsvStream::create_file_only(&path).unwrap();
        let streamed_run = frenet_sim::simulate_streaming(&s, &mut csv, &mut |_| {});
        assert_eq!(
            streamed_run.recorder.rows(),
            0,
            "{tag}: the recorder kept rows"
        );
        assert!(!streamed_run.recorder.enabled(), "{tag}");
        csv.finish(&streamed_run.recorder).unwrap();
        // The same run recorded in memory, written after it.
        let recorded = simulate(&s, true, &mut |_| {});
        assert_eq!(streamed_run.termination, recorded.termination, "{tag}");
        if stop {
            assert!(!recorded.termination.is_completed(), "{tag}");
        }
        let mut after = Vec::new();
        write_timeseries_csv(&mut after, &recorded.recorder).unwrap();
        let streamed = std::fs::read(&path).unwrap();
        assert!(
            streamed == after,
            "{tag}: the file-only stream's file differs"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_csv_stream_whose_writes_fail_reports_it_after_the_run() {
    use frenet_sim::csv_stream::CsvStream;
    // /dev/full opens, and every write to it fails (ENOSPC): the writer thread stops early,
    // the run goes on to its end, and `finish` names the file, in both modes.
    let full = std::path::Path::new("/dev/full");
    if !full.exists() {
        eprintln!("no /dev/full here: skipped");
        return;
    }
    let s = common::scenario(&[("duration = 30.0", "duration = 3.0")]);
    for file_only in [false, true] {
        let mut csv = if file_only {
            CsvStream::create_file_only(full).unwrap()
        } else {
            CsvStream::create(full).unwrap()
        };
        let r = frenet_sim::simulate_streaming(&s, &mut csv, &mut |_| {});
        assert!(r.termination.is_completed(), "{}", r.termination);
        let e = csv
            .finish(&r.recorder)
            .expect_err("writes to /dev/full fail");
        assert!(e.to_string().contains("/dev/full"), "{e}");
    }
}

#[test]
fn a_csv_stream_that_cannot_create_its_file_names_it() {
    let dir = scratch("stream-bad");
    let path = dir.join("missing").join("timeseries.csv");
    let e = frenet_sim::csv_stream::CsvStream::create(&path)
        .err()
        .expect("a file in a missing directory");
    assert!(e.to_string().contains("missing/timeseries.csv"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_applied_torque_equal_to_the_commanded_one_reads_back_bit_for_bit() {
    // u_appliedN's text is copied from uN's when the bits are equal: rows where they are
    // equal, differ, differ only in the sign of zero, or are both NaN.
    let mut rec = Recorder::new(2, &[], false, 4, true);
    let (u1, ua1) = (rec.index("u1").unwrap(), rec.index("u_applied1").unwrap());
    let (u2, ua2) = (rec.index("u2").unwrap(), rec.index("u_applied2").unwrap());
    let pairs = [
        (0.1, 0.1, -2.5, -2.5),
        (0.1, 0.2, 1e300, 1e300),
        (0.0, -0.0, f64::NAN, f64::NAN),
        (-0.0, -0.0, 7.0, -7.0),
    ];
    for &(a, b, c, d) in &pairs {
        let mut row = vec![1.0 / 3.0; rec.width];
        (row[u1], row[ua1], row[u2], row[ua2]) = (a, b, c, d);
        rec.data.extend(row);
    }
    let mut csv = Vec::new();
    write_timeseries_csv(&mut csv, &rec).unwrap();
    let text = std::str::from_utf8(&csv).unwrap();
    let (_, values) = parse(text);
    assert_bits_equal(&values, &rec.data);
    let row3: Vec<&str> = text.lines().nth(3).unwrap().split(',').collect();
    assert_eq!((row3[u1], row3[ua1]), ("0", "-0"), "{text}");
}
