//! Issue 17: long runs stream their records. In `jsonl` and `csv`, `pp plan` / `pp compare`
//! (and `cargo xtask compare`, through the same code) hand each record to the output as soon
//! as its run is done and flush it as one line, so a stopped run keeps what it printed.

use std::cell::RefCell;
use std::io::Write;

use pp_cli::record::{Format, Record, RecordStream};

#[derive(Debug, PartialEq)]
enum Event {
    RunDone(usize),
    Flushed(usize),
}

/// A writer that logs how many bytes it holds at each flush.
struct FlushLog<'a> {
    bytes: Vec<u8>,
    log: &'a RefCell<Vec<Event>>,
}

impl Write for FlushLog<'_> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.bytes.extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.log.borrow_mut().push(Event::Flushed(self.bytes.len()));
        Ok(())
    }
}

const SCENARIO: &str = "[map]\nascii_inline = \"....\\n.##.\\n....\\n\"\n[[query]]\nstart = [0, 0]\ngoal = [3, 2]\n[[query]]\nstart = [3, 0]\ngoal = [0, 2]\n";

#[test]
fn each_record_is_flushed_before_the_next_run_starts() {
    let scenario = pp_facade::Scenario::parse(SCENARIO, "s.toml".as_ref()).unwrap();
    let names = ["bfs".to_owned(), "astar".to_owned(), "rrt-connect".to_owned()];
    for format in [Format::Jsonl, Format::Csv] {
        let log = RefCell::new(Vec::new());
        let mut out = FlushLog { bytes: Vec::new(), log: &log };
        let mut stream = RecordStream::new(&mut out, format).unwrap();
        let c = pp_cli::compare::compare_streaming(
            &scenario,
            &names,
            &Default::default(),
            2,
            |done, _| log.borrow_mut().push(Event::RunDone(done)),
            |r: &Record| Ok(stream.write(r)?),
        )
        .unwrap();
        stream.finish().unwrap();
        let events = log.take();
        // Run i's record is flushed right after run i, before run i + 1 is reported done.
        for (i, w) in events.windows(2).enumerate().filter(|(_, w)| matches!(w[0], Event::RunDone(_))) {
            assert!(matches!(w[1], Event::Flushed(_)), "{format:?}: event {i}: {:?} then {:?}", w[0], w[1]);
        }
        assert_eq!(events.iter().filter(|e| matches!(e, Event::RunDone(_))).count(), c.rows.len());
        // Every flush ends a line; one line per record (and the CSV header with the first).
        let text = String::from_utf8(out.bytes).unwrap();
        let records = c.records();
        let mut ends: Vec<usize> =
            events.iter().filter_map(|e| if let Event::Flushed(n) = e { Some(*n) } else { None }).collect();
        ends.dedup();
        assert!(ends.iter().all(|&n| text.as_bytes()[n - 1] == b'\n'), "{format:?}");
        assert_eq!(ends.len(), records.len(), "{format:?}: one flush per record");
        let expected = match format {
            Format::Csv => pp_cli::record::to_csv(&records).unwrap(),
            _ => pp_cli::record::to_jsonl(&records).unwrap(),
        };
        assert_eq!(text, expected, "{format:?}: the stream is what the batch writer writes");
    }
}

#[test]
fn the_command_line_flushes_one_line_per_record() {
    let dir = std::env::temp_dir().join(format!("pp-cli-streaming-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("s.toml");
    std::fs::write(&file, SCENARIO).unwrap();
    let file = file.to_string_lossy().into_owned();
    for (command, format) in [("plan", "jsonl"), ("compare", "csv"), ("compare", "jsonl")] {
        let log = RefCell::new(Vec::new());
        let mut out = FlushLog { bytes: Vec::new(), log: &log };
        let args = [
            "pp",
            command,
            &file,
            "--algorithm",
            "astar",
            "--algorithm",
            "dijkstra",
            "--repeat",
            "2",
            "--format",
            format,
        ];
        assert_eq!(pp_cli::cli::run_to_writer(args, &mut out), 0);
        let text = String::from_utf8(out.bytes).unwrap();
        let mut ends: Vec<usize> =
            log.take().into_iter().filter_map(|e| if let Event::Flushed(n) = e { Some(n) } else { None }).collect();
        ends.dedup();
        let records = text.lines().count() - usize::from(format == "csv");
        // 2 queries × 2 planners × 2 runs, a median and a mean per planner and query, and
        // per planner over the scenario.
        assert_eq!(records, 8 + 8 + 4, "{command} {format}");
        assert_eq!(ends.len(), records, "{command} {format}: a flush per record");
        assert!(ends.iter().all(|&n| text.as_bytes()[n - 1] == b'\n'));
    }
}
