//! `bike eig`: tables, JSON, CSV, merged mode labels, open stable ranges, backward speeds.

use super::*;

#[test]
fn eig_default_reports_weave_and_capsize_speeds() {
    let o = bike(&["eig"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("weave speed:        4.292382536341 m/s"),
        "{out}"
    );
    assert!(
        out.contains("capsize speed:      6.024262015388 m/s"),
        "{out}"
    );
    // 0:10:0.01 gives 1001 rows.
    let rows = out
        .lines()
        .filter(|l| {
            l.split_whitespace()
                .next()
                .is_some_and(|t| t.parse::<f64>().is_ok())
        })
        .count();
    assert_eq!(rows, 1001);
}

#[test]
fn eig_json_has_the_documented_keys() {
    let o = bike(&["eig", "--speeds", "0:10:0.5", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in [
        "bicycle",
        "speeds",
        "eigenvalues",
        "modes",
        "weave_speed",
        "capsize_speed",
        "stable_speed_ranges",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    let n = v["speeds"].as_array().unwrap().len();
    assert_eq!(n, 21);
    assert_eq!(v["eigenvalues"].as_array().unwrap().len(), n);
    assert_eq!(v["eigenvalues"][3].as_array().unwrap().len(), 4);
    assert_eq!(v["eigenvalues"][3][0].as_array().unwrap().len(), 2);
    assert_eq!(
        v["modes"][3],
        serde_json::json!(["weave", "weave", "capsize", "caster"])
    );
    let w = v["weave_speed"].as_f64().unwrap();
    let c = v["capsize_speed"].as_f64().unwrap();
    assert!((w - 4.29238253634111).abs() < 1e-10 && (c - 6.02426201538837).abs() < 1e-10);
    assert_eq!(v["stable_speed_ranges"], serde_json::json!([[w, c]]));
    assert_eq!(v["bicycle"]["IBxz"], serde_json::json!(2.4));
}

#[test]
fn eig_csv_output_and_plots_are_written_to_files() {
    let dir = scratch("files");
    let csv = dir.join("eig.csv");
    let svg = dir.join("eig.svg");
    let png = dir.join("eig.png");
    let o = bike(&[
        "eig",
        "--format",
        "csv",
        "--output",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(o.stdout.is_empty());
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("speed,weave_a_re,weave_a_im,weave_b_re"));
    assert_eq!(text.lines().count(), 1002);
    let svg_text = std::fs::read_to_string(&svg).unwrap();
    assert!(svg_text.contains("<svg") && svg_text.contains("capsize"));
    let o = bike(&["eig", "--plot", png.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The PNG decodes to the figure's size, on white, with the stable band drawn: its
    // green at 70 % over white, (190, 228, 190) · 0.7 + 255 · 0.3, over a wide stretch.
    let decoder = png::Decoder::new(std::fs::File::open(&png).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut pixels = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut pixels).unwrap();
    assert_eq!((info.width, info.height), (1200, 720));
    assert_eq!(info.color_type, png::ColorType::Rgb);
    assert_eq!(&pixels[..3], &[255, 255, 255]);
    let band = [209.5, 236.1, 209.5];
    let green = pixels
        .chunks(3)
        .filter(|p| {
            p.iter()
                .zip(band)
                .all(|(&c, b)| (c as f64 - b).abs() <= 1.5)
        })
        .count();
    assert!(green > 20_000, "{green} pixels of the stable band");
    // No temporary files are left behind.
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 3, "{names:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// On Fisher the capsize and caster roots form one complex pair from 0.22 to 2.57 m/s: the
/// table notes it, the CSV's mode columns and the JSON's `modes` say `capsize-caster` for both
/// columns there, and `capsize` and `caster` elsewhere.
#[test]
fn merged_modes_are_labelled_in_every_format() {
    let file = measured_files()
        .into_iter()
        .find(|f| f.ends_with("FisherBenchmark.txt"))
        .unwrap();
    let path = file.to_str().unwrap();
    let o = bike(&[
        "eig",
        "--bicycle",
        path,
        "--speeds",
        "0:4:0.5",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let merged = serde_json::json!(["weave", "weave", "capsize-caster", "capsize-caster"]);
    let apart = serde_json::json!(["weave", "weave", "capsize", "caster"]);
    for (i, s) in v["speeds"].as_array().unwrap().iter().enumerate() {
        let s = s.as_f64().unwrap();
        let expect = if s > 0.22 && s < 2.57 {
            &merged
        } else {
            &apart
        };
        assert_eq!(&v["modes"][i], expect, "{s} m/s");
    }
    let o = bike(&[
        "eig",
        "--bicycle",
        path,
        "--speeds",
        "0:4:0.5",
        "--format",
        "csv",
    ]);
    let out = stdout(&o);
    let mut lines = out.lines();
    let header = lines.next().unwrap();
    assert!(
        header.ends_with(",weave_a_mode,weave_b_mode,capsize_mode,caster_mode"),
        "{header}"
    );
    let row = lines.nth(2).unwrap(); // 1 m/s
    assert!(
        row.ends_with(",weave,weave,capsize-caster,capsize-caster"),
        "{row}"
    );
    let o = bike(&["eig", "--bicycle", path, "--speeds", "0:4:0.5"]);
    let table = stdout(&o);
    let one = table
        .lines()
        .find(|l| l.trim_start().starts_with("1.0000"))
        .unwrap();
    assert!(one.ends_with("(capsize-caster pair)"), "{one}");
    let four = table
        .lines()
        .find(|l| l.trim_start().starts_with("4.0000"))
        .unwrap();
    assert!(!four.contains("pair"), "{four}");
    assert!(table.contains("double real root:   0.220340630735 m/s, -3.7052093227 1/s (capsize-caster pair turns complex)"), "{table}");
}

/// Stable to the end of the grid: JSON `null`, and the table says "to at least".
#[test]
fn open_stable_ranges_are_said_open() {
    let o = bike(&["eig", "--speeds", "0:5:0.01", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let w = v["weave_speed"].as_f64().unwrap();
    assert_eq!(v["stable_speed_ranges"], serde_json::json!([[w, null]]));
    let o = bike(&["eig", "--speeds", "0:5:0.01"]);
    assert!(
        stdout(&o).contains("stable speed range: 4.292382536341 to at least 5 m/s"),
        "{}",
        stdout(&o)
    );
    let o = bike(&[
        "sweep",
        "--vary",
        "c=0.08:0.08:0.01",
        "--speeds",
        "0:5:0.1",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["points"][0]["stable_speed_ranges"][0][1].is_null(), "{v}");
}

/// Grids on both sides of zero: the forward critical speeds, nothing reported backwards.
#[test]
fn backward_speeds_report_no_stability_change() {
    let o = bike(&["eig", "--speeds=-10:10:0.01", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v["weave_speed"].as_f64().unwrap() - 4.29238253634111).abs() < 1e-10);
    assert!((v["capsize_speed"].as_f64().unwrap() - 6.02426201538837).abs() < 1e-10);
    let changes = v["stability_changes"].as_array().unwrap();
    assert_eq!(changes.len(), 2);
    assert!(changes.iter().all(|c| c["speed"].as_f64().unwrap() > 0.0));
    assert_eq!(changes[0]["mode"], "weave");
    assert_eq!(changes[1]["mode"], "capsize");
    // At -5 m/s the modes keep their forward names.
    let i = v["speeds"]
        .as_array()
        .unwrap()
        .iter()
        .position(|s| s.as_f64() == Some(-5.0))
        .unwrap();
    assert_eq!(
        v["modes"][i],
        serde_json::json!(["weave", "weave", "capsize", "caster"])
    );
    let o = bike(&["eig", "--speeds=-10:0:0.01"]);
    let out = stdout(&o);
    assert!(!out.contains("stability change"), "{out}");
    assert!(out.contains("weave speed:        none in range"), "{out}");
}
