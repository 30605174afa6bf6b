//! `geardyn synth` and `geardyn diagnose`: the recording files agree with
//! each other, a diagnosis reads any of them and finds the synthesized
//! fault, the library is cached, and bad recordings are refused (exit 2,
//! the reason named, nothing written).

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use serde_json::Value;

fn geardyn() -> Command {
    Command::cargo_bin("geardyn").unwrap()
}

fn synth(out: &Path, extra: &[&str]) {
    geardyn()
        .args([
            "synth",
            "--fs",
            "20000",
            "--duration",
            "2",
            "--out",
            out.to_str().unwrap(),
        ])
        .args(extra)
        .assert()
        .success();
}

fn json(p: PathBuf) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn diagnose(signal: &Path, cache: &Path, out: &Path, extra: &[&str]) -> assert_cmd::assert::Assert {
    geardyn()
        .args([
            "diagnose",
            "--signal",
            signal.to_str().unwrap(),
            "--cache",
            cache.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .args(extra)
        .assert()
}

#[test]
fn synth_files_agree_and_diagnose_finds_the_crack_from_each() {
    let dir = tempfile::tempdir().unwrap();
    let rec = dir.path().join("rec");
    synth(
        &rec,
        &[
            "--crack-pct",
            "40",
            "--tooth",
            "11",
            "--speed-drift-pct",
            "2",
            "--housing",
            "heldout",
            "--seed",
            "3",
        ],
    );
    let meta = json(rec.join("recording.json"));
    assert_eq!(meta["sample_rate_hz"], 20000.0);
    assert_eq!(meta["samples"], 40000);
    assert_eq!(meta["truth"]["fault_type"], "crack");
    assert!((meta["truth"]["severity"].as_f64().unwrap() - 40.0).abs() < 1e-9);
    let s = geardyn_scenario::recording::read_signals(&rec.join("recording.wav")).unwrap();
    let c = geardyn_scenario::recording::read_signals(&rec.join("recording.csv")).unwrap();
    let n = geardyn_scenario::recording::read_signals(&rec.join("recording.npy")).unwrap();
    assert_eq!(s.names(), ["acceleration_m_per_s2", "tacho_v"]);
    assert_eq!(c.names(), s.names());
    assert_eq!(n.names(), s.names());
    for sig in [&s, &c, &n] {
        assert!((sig.sample_rate_hz.unwrap() - 20000.0).abs() < 1e-6);
    }
    let (a_wav, a_npy) = (
        s.channel("acceleration_m_per_s2").unwrap(),
        n.channel("acceleration_m_per_s2").unwrap(),
    );
    let scale = a_npy.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (x, y) in a_wav.iter().zip(a_npy) {
        assert!(
            (x - y).abs() <= 1e-6 * scale,
            "float32 WAV against float64 NPY"
        );
    }
    assert_eq!(c.channel("tacho_v").unwrap(), n.channel("tacho_v").unwrap());

    let cache = dir.path().join("cache");
    let mut answers = Vec::new();
    for (i, f) in ["recording.wav", "recording.csv", "recording.npy"]
        .iter()
        .enumerate()
    {
        let out = dir.path().join(format!("d{i}"));
        diagnose(&rec.join(f), &cache, &out, &["--tacho", "tacho_v"]).success();
        let sm = json(out.join("summary.json"));
        for k in [
            "fault_type",
            "probabilities",
            "severity",
            "speed_rpm",
            "revolutions",
            "library",
            "evidence",
        ] {
            assert!(!sm[k].is_null(), "{k}");
        }
        for k in [
            "index.html",
            "evidence.png",
            "evidence.svg",
            "tsa.csv",
            "fits.csv",
            "indicators.json",
        ] {
            assert!(out.join(k).exists(), "{k}");
        }
        assert_eq!(
            sm["library"]["hit"],
            i > 0,
            "the first run builds, the others read the cache"
        );
        answers.push(sm);
    }
    for sm in &answers {
        assert_eq!(sm["fault_type"], "crack");
        assert_eq!(sm["severity"]["unit"], "crack_pct");
        let est = sm["severity"]["estimate"].as_f64().unwrap();
        // 15 % of the library's 0..75 % range.
        assert!((est - 40.0).abs() <= 0.15 * 75.0, "{est}");
        let v = sm["speed_rpm"].as_f64().unwrap();
        assert!((v - 3000.0).abs() < 3.0, "mean speed {v}");
        assert_eq!(sm["revolutions"], answers[0]["revolutions"]);
    }
    // The same samples: CSV and NPY hold the same float64 numbers.
    assert_eq!(answers[1]["severity"], answers[2]["severity"]);
}

#[test]
fn a_healthy_recording_is_healthy_and_a_speed_without_tacho_works() {
    let dir = tempfile::tempdir().unwrap();
    let rec = dir.path().join("rec");
    synth(&rec, &["--speed-fluctuation-pct", "0", "--seed", "5"]);
    let cache = dir.path().join("cache");
    for (i, extra) in [vec!["--tacho", "tacho_v"], vec!["--speed", "2990"]]
        .iter()
        .enumerate()
    {
        let out = dir.path().join(format!("d{i}"));
        diagnose(&rec.join("recording.wav"), &cache, &out, extra).success();
        let sm = json(out.join("summary.json"));
        assert_eq!(sm["fault_type"], "healthy", "{extra:?}");
        assert_eq!(sm["severity"]["unit"], "none");
        let v = sm["speed_rpm"].as_f64().unwrap();
        assert!((v - 3000.0).abs() < 0.5, "{extra:?}: {v}");
    }
}

/// Runs diagnose expecting exit 2 with `needle` in stderr and no output.
fn refused(signal: &Path, extra: &[&str], needle: &str) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let a = diagnose(signal, &dir.path().join("cache"), &out, extra).code(2);
    let err = String::from_utf8_lossy(&a.get_output().stderr).to_string();
    assert!(err.contains(needle), "{needle:?} not in: {err}");
    assert!(!out.exists(), "nothing written on a refused input");
}

/// `recording.csv` rewritten by `edit(row, cells)`, without its time column
/// when `drop_time`.
fn edited_csv(
    rec: &Path,
    name: &str,
    drop_time: bool,
    edit: impl Fn(usize, &mut Vec<String>),
) -> PathBuf {
    let text = std::fs::read_to_string(rec.join("recording.csv")).unwrap();
    let mut out = String::new();
    for (i, line) in text.lines().enumerate() {
        let mut cells: Vec<String> = line.split(',').map(str::to_string).collect();
        if i > 0 {
            edit(i - 1, &mut cells);
        }
        if drop_time {
            cells.remove(0);
        }
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    let p = rec.join(name);
    std::fs::write(&p, out).unwrap();
    p
}

#[test]
fn bad_recordings_are_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let rec = dir.path().join("rec");
    synth(&rec, &["--crack-pct", "30"]);
    let wav = rec.join("recording.wav");
    // Wrong sample rate: against the file's header, and for a given speed
    // (no mesh line where the speed puts it; below the mesh frequency).
    refused(
        &wav,
        &["--tacho", "tacho_v", "--fs", "25000"],
        "wrong sample rate",
    );
    let bare = edited_csv(&rec, "bare.csv", true, |_, _| {});
    refused(&bare, &["--speed", "3000", "--fs", "16000"], "no mesh line");
    refused(
        &bare,
        &["--speed", "3000", "--fs", "3000"],
        "sample_rate_hz",
    );
    refused(&bare, &["--speed", "3000"], "give --fs");
    // Too few revolutions: 0.3 s at 3000 rpm is 15.
    let short = dir.path().join("short");
    geardyn()
        .args([
            "synth",
            "--fs",
            "20000",
            "--duration",
            "0.3",
            "--out",
            short.to_str().unwrap(),
        ])
        .assert()
        .success();
    refused(
        &short.join("recording.wav"),
        &["--tacho", "tacho_v"],
        "too few revolutions",
    );
    // A tacho with missing pulses: the 40th pulse (at t = 0.78 s) blanked.
    let missing = edited_csv(&rec, "missing.csv", false, |i, c| {
        if (15_500..15_800).contains(&i) {
            c[2] = "0".into();
        }
    });
    refused(&missing, &["--tacho", "tacho_v"], "missing tacho pulses");
    // A NaN in the signal, and a signal of NaNs.
    let one_nan = edited_csv(&rec, "nan.csv", false, |i, c| {
        if i == 1234 {
            c[1] = "NaN".into();
        }
    });
    refused(&one_nan, &["--tacho", "tacho_v"], "signal[1234] = NaN");
    let all_nan = edited_csv(&rec, "allnan.csv", false, |_, c| c[1] = "nan".into());
    refused(&all_nan, &["--tacho", "tacho_v"], "must be finite");
    // A channel that is not there.
    refused(
        &wav,
        &["--tacho", "tacho_v", "--channel", "mic"],
        "--channel",
    );
}

/// `geardyn synth` killed while it writes: the folder holds the whole set
/// or does not exist. The process is killed as soon as its hidden staging
/// folder appears beside the target (the files are being written then);
/// should it finish first, the set must be whole.
#[test]
fn an_interrupted_synth_leaves_the_whole_set_or_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rec");
    let bin = assert_cmd::cargo::cargo_bin("geardyn");
    let mut interrupted = 0;
    for attempt in 0..3 {
        // The last attempt's folder and any staging folder a kill left.
        for e in std::fs::read_dir(dir.path())
            .unwrap()
            .filter_map(|e| e.ok())
        {
            let _ = std::fs::remove_dir_all(e.path());
        }
        let mut child = std::process::Command::new(&bin)
            .args(["synth", "--fs", "50000", "--duration", "8", "--seed"])
            .arg((attempt + 1).to_string())
            .arg("--out")
            .arg(&out)
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let staging = || {
            std::fs::read_dir(dir.path())
                .unwrap()
                .filter_map(|e| e.ok())
                .any(|e| e.file_name().to_string_lossy().starts_with(".rec.set-"))
        };
        let started = std::time::Instant::now();
        let mut killed = false;
        while started.elapsed().as_secs() < 120 {
            if staging() {
                child.kill().unwrap();
                killed = true;
                break;
            }
            if child.try_wait().unwrap().is_some() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_micros(200));
        }
        child.wait().unwrap();
        if out.exists() {
            let mut names: Vec<String> = std::fs::read_dir(&out)
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect();
            names.sort();
            assert_eq!(
                names,
                [
                    "recording.csv",
                    "recording.json",
                    "recording.npy",
                    "recording.wav"
                ]
            );
            let meta = json(out.join("recording.json"));
            let n = meta["samples"].as_u64().unwrap() as usize;
            let rows = std::fs::read_to_string(out.join("recording.csv"))
                .unwrap()
                .lines()
                .count();
            assert_eq!(rows, n + 1, "the CSV is whole");
            let wav = std::fs::read(out.join("recording.wav")).unwrap();
            assert_eq!(wav.len(), 44 + 2 * 4 * n, "the WAV is whole");
        } else if killed {
            interrupted += 1;
        }
    }
    eprintln!("{interrupted} of 3 synths killed while writing left nothing");
    // A folder holding other files is refused before anything is written.
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let a = geardyn()
        .args(["synth", "--fs", "20000", "--duration", "1", "--out"])
        .arg(&out)
        .assert()
        .code(2);
    let err = String::from_utf8_lossy(&a.get_output().stderr).to_string();
    assert!(err.contains("notes.txt"), "{err}");
    assert_eq!(std::fs::read_dir(&out).unwrap().count(), 1);
}
