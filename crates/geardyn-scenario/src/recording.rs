//! Recording files: what `geardyn synth` writes and `geardyn diagnose`
//! reads, for both front ends.
//!
//! - WAV (RIFF `WAVE`): written as 32-bit IEEE float (format 3), one
//!   channel per signal, the sample rate in the header; read as 16-, 24- or
//!   32-bit integer PCM (format 1, scaled to [-1, 1)) or 32- or 64-bit float
//!   (format 3, or `WAVE_FORMAT_EXTENSIBLE` with either sub-format)
//!   (Microsoft, *Multimedia Programming Interface and Data Specifications
//!   1.0*, 1991; the extensible header of the *WAVEFORMATEXTENSIBLE*
//!   documentation).
//! - CSV: a header row of channel names, one row per sample; a `time_s`
//!   column gives the sample rate (uniform spacing checked).
//! - NPY: a 1-D or 2-D little-endian float64 or float32 array in C order,
//!   one column per channel (NumPy's format version 1.0/2.0).
//! - A JSON sidecar (`<stem>.json` beside the file, as `recording.json`
//!   beside `recording.wav`): `sample_rate_hz` and `channels` (the names of
//!   the columns, `time_s` included where the file has it) name the
//!   channels of a WAV or NPY file and give its rate.

use std::path::Path;

use anyhow::{Context, Result};
use serde_json::Value;

use crate::scenario::ScenarioError;

/// A recording read from a file: named channels at one sample rate.
#[derive(Debug, Clone, PartialEq)]
pub struct Signals {
    /// Sample rate from the file (WAV header, CSV time column or sidecar),
    /// if it has one \[Hz\].
    pub sample_rate_hz: Option<f64>,
    /// Name and samples of each channel.
    pub channels: Vec<(String, Vec<f64>)>,
}

fn err(msg: String) -> anyhow::Error {
    ScenarioError(msg).into()
}

impl Signals {
    /// The channel named `name`, or numbered `name` (0-based).
    pub fn channel(&self, name: &str) -> Option<&[f64]> {
        if let Some((_, v)) = self.channels.iter().find(|(n, _)| n == name) {
            return Some(v);
        }
        name.parse::<usize>()
            .ok()
            .and_then(|i| self.channels.get(i))
            .map(|(_, v)| v.as_slice())
    }

    /// Names of the channels, for messages.
    pub fn names(&self) -> Vec<&str> {
        self.channels.iter().map(|(n, _)| n.as_str()).collect()
    }
}

/// Encodes channels of equal length as a 32-bit float WAV at `sample_rate_hz`.
pub fn wav_f32(sample_rate_hz: u32, channels: &[&[f64]]) -> Vec<u8> {
    let nch = channels.len() as u16;
    let n = channels.first().map_or(0, |c| c.len());
    let data_len = (n * channels.len() * 4) as u32;
    let mut b = Vec::with_capacity(data_len as usize + 44);
    b.extend_from_slice(b"RIFF");
    b.extend_from_slice(&(36 + data_len).to_le_bytes());
    b.extend_from_slice(b"WAVEfmt ");
    b.extend_from_slice(&16u32.to_le_bytes());
    b.extend_from_slice(&3u16.to_le_bytes());
    b.extend_from_slice(&nch.to_le_bytes());
    b.extend_from_slice(&sample_rate_hz.to_le_bytes());
    b.extend_from_slice(&(sample_rate_hz * 4 * nch as u32).to_le_bytes());
    b.extend_from_slice(&(4 * nch).to_le_bytes());
    b.extend_from_slice(&32u16.to_le_bytes());
    b.extend_from_slice(b"data");
    b.extend_from_slice(&data_len.to_le_bytes());
    for i in 0..n {
        for c in channels {
            b.extend_from_slice(&(c[i] as f32).to_le_bytes());
        }
    }
    b
}

/// Decodes a WAV file's bytes: the sample rate and the channels.
pub fn parse_wav(bytes: &[u8], origin: &str) -> Result<(f64, Vec<Vec<f64>>)> {
    let bad = |what: &str| {
        err(format!(
            "{origin}: not a WAV file this reader handles: {what}"
        ))
    };
    if bytes.len() < 12 || &bytes[0..4] != b"RIFF" || &bytes[8..12] != b"WAVE" {
        return Err(bad("no RIFF/WAVE header"));
    }
    let u16_at = |i: usize| u16::from_le_bytes([bytes[i], bytes[i + 1]]);
    let u32_at =
        |i: usize| u32::from_le_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
    let mut pos = 12;
    let mut fmt: Option<(u16, u16, u32, u16)> = None;
    while pos + 8 <= bytes.len() {
        let id = &bytes[pos..pos + 4];
        let len = u32_at(pos + 4) as usize;
        let body = pos + 8;
        let end = (body + len).min(bytes.len());
        if id == b"fmt " {
            if len < 16 {
                return Err(bad("a short fmt chunk"));
            }
            let mut format = u16_at(body);
            if format == 0xFFFE && len >= 40 {
                format = u16_at(body + 24);
            }
            fmt = Some((
                format,
                u16_at(body + 2),
                u32_at(body + 4),
                u16_at(body + 14),
            ));
        } else if id == b"data" {
            let (format, nch, rate, bits) = fmt.ok_or_else(|| bad("data before fmt"))?;
            if nch == 0 {
                return Err(bad("zero channels"));
            }
            let width = (bits as usize).div_ceil(8);
            let frame = width * nch as usize;
            let data = &bytes[body..end];
            let frames = data.len() / frame;
            let mut ch = vec![Vec::with_capacity(frames); nch as usize];
            for f in 0..frames {
                for (c, out) in ch.iter_mut().enumerate() {
                    let s = &data[f * frame + c * width..f * frame + (c + 1) * width];
                    let v = match (format, bits) {
                        (3, 32) => f32::from_le_bytes([s[0], s[1], s[2], s[3]]) as f64,
                        (3, 64) => f64::from_le_bytes(s.try_into().expect("8 bytes")),
                        (1, 16) => i16::from_le_bytes([s[0], s[1]]) as f64 / 32768.0,
                        (1, 24) => {
                            (i32::from_le_bytes([0, s[0], s[1], s[2]]) >> 8) as f64 / 8_388_608.0
                        }
                        (1, 32) => i32::from_le_bytes([s[0], s[1], s[2], s[3]]) as f64 / 2_147_483_648.0,
                        _ => {
                            return Err(bad(&format!(
                                "format {format} with {bits} bits (16/24/32-bit PCM and 32/64-bit float are read)"
                            )))
                        }
                    };
                    out.push(v);
                }
            }
            return Ok((rate as f64, ch));
        }
        pos = body + len + (len & 1);
    }
    Err(bad("no data chunk"))
}

fn parse_npy(bytes: &[u8], origin: &str) -> Result<Vec<Vec<f64>>> {
    let bad = |what: &str| {
        err(format!(
            "{origin}: not an NPY array this reader handles: {what}"
        ))
    };
    if bytes.len() < 10 || &bytes[0..6] != b"\x93NUMPY" {
        return Err(bad("no NPY magic"));
    }
    let (hlen, hstart) = match bytes[6] {
        1 => (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10),
        _ if bytes.len() >= 12 => (
            u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize,
            12,
        ),
        _ => return Err(bad("a short header")),
    };
    let header = std::str::from_utf8(
        bytes
            .get(hstart..hstart + hlen)
            .ok_or_else(|| bad("a short header"))?,
    )
    .map_err(|_| bad("a header that is not text"))?;
    let width = if header.contains("'<f8'") {
        8
    } else if header.contains("'<f4'") {
        4
    } else {
        return Err(bad(&format!(
            "dtype in {header:?} (little-endian float64 or float32 are read)"
        )));
    };
    if header.contains("'fortran_order': True") {
        return Err(bad("Fortran order (C order is read)"));
    }
    let shape_txt = header
        .split("'shape':")
        .nth(1)
        .and_then(|r| r.split('(').nth(1))
        .and_then(|r| r.split(')').next())
        .ok_or_else(|| bad("no shape"))?;
    let dims: Vec<usize> = shape_txt
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| {
            s.parse::<usize>()
                .map_err(|_| bad("a shape that is not integers"))
        })
        .collect::<Result<_>>()?;
    let (rows, cols) = match dims.as_slice() {
        [n] => (*n, 1),
        [n, c] => (*n, *c),
        _ => return Err(bad("an array of more than 2 dimensions")),
    };
    let data = &bytes[hstart + hlen..];
    if data.len() < rows * cols * width {
        return Err(bad("fewer values than the shape"));
    }
    let mut ch = vec![Vec::with_capacity(rows); cols];
    for r in 0..rows {
        for (c, out) in ch.iter_mut().enumerate() {
            let i = (r * cols + c) * width;
            let s = &data[i..i + width];
            out.push(if width == 8 {
                f64::from_le_bytes(s.try_into().expect("8 bytes"))
            } else {
                f32::from_le_bytes(s.try_into().expect("4 bytes")) as f64
            });
        }
    }
    Ok(ch)
}

fn parse_csv(text: &str, origin: &str) -> Result<(Vec<String>, Vec<Vec<f64>>)> {
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<String> = lines
        .next()
        .ok_or_else(|| err(format!("{origin}: an empty CSV file")))?
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let numeric_header = header.iter().all(|h| h.parse::<f64>().is_ok());
    let mut cols = vec![Vec::new(); header.len()];
    let mut push_row = |row: &str, line: usize| -> Result<()> {
        let cells: Vec<&str> = row.split(',').collect();
        if cells.len() != cols.len() {
            return Err(err(format!(
                "{origin}: line {line} has {} cells, the header {}",
                cells.len(),
                cols.len()
            )));
        }
        for (c, cell) in cols.iter_mut().zip(cells) {
            let t = cell.trim();
            // "nan" parses to NaN: the signal check names it later.
            c.push(
                t.parse::<f64>()
                    .map_err(|_| err(format!("{origin}: line {line}: {t:?} is not a number")))?,
            );
        }
        Ok(())
    };
    let names = if numeric_header {
        push_row(&header.join(","), 1)?;
        (0..header.len()).map(|i| format!("ch{i}")).collect()
    } else {
        header
    };
    for (i, l) in lines.enumerate() {
        push_row(l, i + 2)?;
    }
    Ok((names, cols))
}

/// Reads a recording (`.wav`, `.csv` or `.npy`, with its JSON sidecar
/// where there is one).
pub fn read_signals(path: &Path) -> Result<Signals> {
    let origin = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| err(format!("cannot read {origin}: {e}")))?;
    let sidecar = path.with_extension("json");
    let side: Option<Value> = match std::fs::read_to_string(&sidecar) {
        Ok(t) => Some(
            serde_json::from_str(&t)
                .with_context(|| format!("{}: not valid JSON", sidecar.display()))?,
        ),
        Err(_) => None,
    };
    let side_rate = side.as_ref().and_then(|s| s["sample_rate_hz"].as_f64());
    let side_names: Option<Vec<String>> = side.as_ref().and_then(|s| {
        s["channels"].as_array().map(|a| {
            a.iter()
                .filter_map(|v| v.as_str().map(str::to_string))
                .collect()
        })
    });
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let name = |i: usize, cols: usize, with_time: bool| -> String {
        side_names
            .as_ref()
            .and_then(|n| {
                // The sidecar lists time_s first; a WAV has no time column.
                let n: Vec<&String> = if with_time || n.len() == cols {
                    n.iter().collect()
                } else {
                    n.iter().filter(|s| *s != "time_s").collect()
                };
                (n.len() == cols).then(|| n[i].clone())
            })
            .unwrap_or_else(|| format!("ch{i}"))
    };
    let mut sig = match ext.as_str() {
        "wav" => {
            let (rate, ch) = parse_wav(&bytes, &origin)?;
            let cols = ch.len();
            Signals {
                sample_rate_hz: Some(rate),
                channels: ch
                    .into_iter()
                    .enumerate()
                    .map(|(i, v)| (name(i, cols, false), v))
                    .collect(),
            }
        }
        "npy" => {
            let ch = parse_npy(&bytes, &origin)?;
            let cols = ch.len();
            Signals {
                sample_rate_hz: side_rate,
                channels: ch
                    .into_iter()
                    .enumerate()
                    .map(|(i, v)| (name(i, cols, true), v))
                    .collect(),
            }
        }
        "csv" => {
            let text =
                String::from_utf8(bytes).map_err(|_| err(format!("{origin}: not UTF-8 text")))?;
            let (names, cols) = parse_csv(&text, &origin)?;
            Signals {
                sample_rate_hz: side_rate,
                channels: names.into_iter().zip(cols).collect(),
            }
        }
        _ => {
            return Err(err(format!(
                "invalid signal file {origin}: the extension must be .wav, .csv or .npy"
            )))
        }
    };
    // A time column gives the rate and is not a signal.
    if let Some(i) = sig.channels.iter().position(|(n, _)| n == "time_s") {
        let (_, t) = sig.channels.remove(i);
        if t.len() >= 2 {
            let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
            let worst = t
                .windows(2)
                .map(|w| ((w[1] - w[0]) - dt).abs())
                .fold(0.0, f64::max);
            if !(dt > 0.0 && worst <= 1e-3 * dt) {
                return Err(err(format!(
                    "invalid time_s column of {origin}: the samples must be evenly spaced (step {dt} s, off by up to {worst} s)"
                )));
            }
            let rate = 1.0 / dt;
            if let Some(r) = sig.sample_rate_hz {
                if (r - rate).abs() > 1e-6 * r {
                    return Err(err(format!(
                        "wrong sample rate: {origin}'s time_s column gives {rate} Hz, its sidecar {r} Hz"
                    )));
                }
            }
            sig.sample_rate_hz = Some(rate);
        }
    }
    if sig.channels.is_empty() {
        return Err(err(format!("{origin}: no signal channel")));
    }
    Ok(sig)
}

/// Checks that `dir` can take the set `names` ([`write_set`]): absent, or a
/// folder holding only files of `names`.
pub fn check_set_folder(dir: &Path, names: &[&str]) -> Result<()> {
    if dir.exists() {
        if !dir.is_dir() {
            return Err(err(format!(
                "invalid --out {}: it is a file, not a folder",
                dir.display()
            )));
        }
        let others: Vec<String> = std::fs::read_dir(dir)
            .with_context(|| format!("reading {}", dir.display()))?
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| !names.contains(&n.as_str()))
            .collect();
        if !others.is_empty() {
            return Err(err(format!(
                "invalid --out {}: it holds other files ({}); the recording's files are written as a set into a folder of their own: name a new or empty folder, or one holding only an earlier recording",
                dir.display(),
                others.join(", ")
            )));
        }
    }
    Ok(())
}

/// Writes the files `names` (each file's bytes from `produce`) into the
/// folder `dir` as one set: all into a new hidden folder beside `dir`
/// (`.<dir>.set-<pid>-<ns>.tmp`, each file synced), then that folder
/// renamed to `dir`, so an interrupted or failed write leaves either the
/// whole new set or none of it (the staging folder, hidden, beside).
///
/// `dir` may not exist, or hold nothing but files of `names` (an earlier
/// set, renamed aside and removed once the new one is in place; a crash
/// between those two renames leaves no `dir`, the old set in a hidden
/// folder beside it). A `dir` that holds anything else is refused before
/// anything is written: the set needs a folder of its own.
pub fn write_set(
    dir: &Path,
    names: &[&str],
    mut produce: impl FnMut(&str) -> Result<Vec<u8>>,
) -> Result<()> {
    use std::io::Write;
    check_set_folder(dir, names)?;
    let parent = dir
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent)
        .with_context(|| format!("creating folder {}", parent.display()))?;
    let base = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let tag = format!("{}-{nanos}", std::process::id());
    let stage = parent.join(format!(".{base}.set-{tag}.tmp"));
    std::fs::create_dir(&stage).with_context(|| format!("creating {}", stage.display()))?;
    let staged = (|| -> Result<()> {
        for name in names {
            let bytes = produce(name)?;
            let p = stage.join(name);
            let mut f =
                std::fs::File::create(&p).with_context(|| format!("writing {}", p.display()))?;
            f.write_all(&bytes)
                .and_then(|_| f.sync_all())
                .with_context(|| format!("writing {}", p.display()))?;
        }
        Ok(())
    })();
    if let Err(e) = staged {
        let _ = std::fs::remove_dir_all(&stage);
        return Err(e);
    }
    let old = parent.join(format!(".{base}.old-{tag}.tmp"));
    let had_old = dir.exists();
    let swap = (|| -> std::io::Result<()> {
        if had_old {
            std::fs::rename(dir, &old)?;
        }
        std::fs::rename(&stage, dir)
    })();
    if let Err(e) = swap {
        if had_old && !dir.exists() {
            let _ = std::fs::rename(&old, dir);
        }
        let _ = std::fs::remove_dir_all(&stage);
        return Err(e).with_context(|| format!("moving the recording into {}", dir.display()));
    }
    if had_old {
        let _ = std::fs::remove_dir_all(&old);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wav_round_trips_and_integer_pcm_reads() {
        let a: Vec<f64> = (0..100).map(|i| (i as f64 * 0.1).sin()).collect();
        let b: Vec<f64> = (0..100)
            .map(|i| if i % 10 < 3 { 5.0 } else { 0.0 })
            .collect();
        let bytes = wav_f32(48_000, &[&a, &b]);
        let (rate, ch) = parse_wav(&bytes, "t").unwrap();
        assert_eq!(rate, 48_000.0);
        assert_eq!(ch.len(), 2);
        for (x, y) in ch[0].iter().zip(&a) {
            assert!((x - y).abs() < 1e-7);
        }
        assert_eq!(ch[1], b);
        // 16-bit PCM, one channel: 0x4000 is 0.5.
        let mut w = Vec::new();
        w.extend_from_slice(b"RIFF");
        w.extend_from_slice(&40u32.to_le_bytes());
        w.extend_from_slice(b"WAVEfmt ");
        w.extend_from_slice(&16u32.to_le_bytes());
        for v in [1u16, 1] {
            w.extend_from_slice(&v.to_le_bytes());
        }
        w.extend_from_slice(&8000u32.to_le_bytes());
        w.extend_from_slice(&16000u32.to_le_bytes());
        w.extend_from_slice(&2u16.to_le_bytes());
        w.extend_from_slice(&16u16.to_le_bytes());
        w.extend_from_slice(b"data");
        w.extend_from_slice(&4u32.to_le_bytes());
        w.extend_from_slice(&0x4000i16.to_le_bytes());
        w.extend_from_slice(&(-0x8000i16).to_le_bytes());
        let (rate, ch) = parse_wav(&w, "t").unwrap();
        assert_eq!((rate, ch[0].clone()), (8000.0, vec![0.5, -1.0]));
        assert!(parse_wav(b"RIFX....WAVE", "t").is_err());
    }

    #[test]
    fn csv_time_column_gives_the_rate_and_uneven_time_is_refused() {
        let (names, cols) = parse_csv("time_s,acc\n0,1\n0.5,2\n", "t").unwrap();
        assert_eq!(names, ["time_s", "acc"]);
        assert_eq!(cols[1], [1.0, 2.0]);
        let dir = tempdir();
        let p = dir.join("r.csv");
        std::fs::write(&p, "time_s,acc\n0,1\n0.001,nan\n0.002,3\n").unwrap();
        let s = read_signals(&p).unwrap();
        assert!((s.sample_rate_hz.unwrap() - 1000.0).abs() < 1e-9);
        assert!(s.channel("acc").unwrap()[1].is_nan());
        std::fs::write(&p, "time_s,acc\n0,1\n0.001,2\n0.003,3\n").unwrap();
        let e = read_signals(&p).unwrap_err().to_string();
        assert!(e.contains("evenly spaced"), "{e}");
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn a_set_is_written_whole_or_not_at_all() {
        let root = std::env::temp_dir().join(format!("geardyn-set-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        std::fs::create_dir_all(&root).unwrap();
        let dir = root.join("rec");
        let names = ["a.wav", "a.csv", "a.json"];
        fn content(tag: &'static str) -> impl FnMut(&str) -> Result<Vec<u8>> {
            move |n| Ok(format!("{tag} {n}").into_bytes())
        }
        write_set(&dir, &names, content("one")).unwrap();
        let read = |n: &str| std::fs::read_to_string(dir.join(n)).unwrap();
        assert_eq!(read("a.json"), "one a.json");
        // Interrupted at the third file (the producer fails): the earlier
        // set is untouched, no staging folder is left.
        let mut calls = 0;
        let e = write_set(&dir, &names, |n| {
            calls += 1;
            if calls == 3 {
                Err(err("interrupted".into()))
            } else {
                Ok(format!("two {n}").into_bytes())
            }
        })
        .unwrap_err();
        assert!(e.to_string().contains("interrupted"));
        for n in names {
            assert_eq!(read(n), format!("one {n}"));
        }
        let entries = |d: &Path| -> Vec<String> {
            let mut v: Vec<String> = std::fs::read_dir(d)
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect();
            v.sort();
            v
        };
        assert_eq!(entries(&root), ["rec"]);
        // Interrupted on a new folder: nothing at all.
        let fresh = root.join("fresh");
        assert!(write_set(&fresh, &names, |_| Err(err("stop".into()))).is_err());
        assert!(!fresh.exists());
        assert_eq!(entries(&root), ["rec"]);
        // A whole new set replaces the old one.
        write_set(&dir, &names, content("three")).unwrap();
        for n in names {
            assert_eq!(read(n), format!("three {n}"));
        }
        assert_eq!(entries(&root), ["rec"]);
        // A folder with other files is refused, untouched.
        std::fs::write(dir.join("notes.txt"), "mine").unwrap();
        let e = write_set(&dir, &names, content("four"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("notes.txt") && e.contains("folder of their own"),
            "{e}"
        );
        assert_eq!(read("a.csv"), "three a.csv");
        std::fs::remove_dir_all(root).ok();
    }

    fn tempdir() -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("geardyn-rec-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }
}
