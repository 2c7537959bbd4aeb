//! Output paths that are not plain files, and figures checked by what they draw.

use super::*;

/// `--output`, `--csv` and `--plot` write through links, to FIFOs and to `-` without
/// replacing them; regular files are replaced whole.
#[test]
fn output_paths_that_are_not_plain_files() {
    let dir = scratch("paths");
    // `-` is standard output.
    let o = bike(&[
        "eig", "--speeds", "0:1:0.5", "--format", "csv", "--output", "-",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).starts_with("speed,weave_a_re"), "{}", stdout(&o));
    assert!(!std::path::Path::new("-").exists());
    // A link is written through; it stays a link.
    let target = dir.join("target.csv");
    std::fs::write(&target, "stale").unwrap();
    let link = dir.join("link.csv");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let o = bike(&[
        "eig",
        "--speeds",
        "0:1:0.5",
        "--format",
        "csv",
        "--output",
        link.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert!(
        std::fs::read_to_string(&target)
            .unwrap()
            .starts_with("speed,")
    );
    // A plot through a link.
    let plot_target = dir.join("figure.svg");
    let plot_link = dir.join("plot-link.svg");
    std::os::unix::fs::symlink(&plot_target, &plot_link).unwrap();
    let o = bike(&[
        "eig",
        "--speeds",
        "0:1:0.5",
        "--plot",
        plot_link.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        std::fs::read_to_string(&plot_target)
            .unwrap()
            .contains("<svg")
    );
    assert!(
        std::fs::symlink_metadata(&plot_link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    // A FIFO gets the output and stays a FIFO.
    let fifo = dir.join("pipe.csv");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(&fifo).unwrap())
    };
    let o = bike(&["sim", "--duration", "0.2", "--csv", fifo.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(reader.join().unwrap().starts_with("time,"));
    assert!(!std::fs::metadata(&fifo).unwrap().is_file());
    // /dev/stdout is written to, not replaced.
    let o = bike(&[
        "sim",
        "--duration",
        "0.2",
        "--format",
        "json",
        "--csv",
        "/dev/stdout",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("time,"), "{}", stdout(&o));
    assert!(!std::fs::symlink_metadata("/dev/stdout").unwrap().is_file());
    // No temporary files left behind.
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp-"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The texts of an SVG figure with their anchor positions.
fn svg_texts(svg: &str) -> Vec<(f64, f64, String)> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find("<text ") {
        rest = &rest[i..];
        let head_end = rest.find('>').unwrap();
        let head = &rest[..head_end];
        let attr = |name: &str| -> f64 {
            let k = head.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
            head[k..k + head[k..].find('"').unwrap()].parse().unwrap()
        };
        let body_end = rest.find("</text>").unwrap();
        let text = rest[head_end + 1..body_end].trim().to_string();
        out.push((attr("x"), attr("y"), text));
        rest = &rest[body_end..];
    }
    out
}

/// The point lists of the SVG polylines drawn in `stroke` colour.
fn svg_polylines(svg: &str, stroke: &str) -> Vec<Vec<(f64, f64)>> {
    svg.split("<polyline ")
        .skip(1)
        .filter(|p| p.contains(&format!("stroke=\"{stroke}\"")))
        .map(|p| {
            let k = p.find("points=\"").unwrap() + 8;
            p[k..k + p[k..].find('"').unwrap()]
                .split_whitespace()
                .map(|xy| {
                    let (x, y) = xy.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect()
        })
        .collect()
}

/// The legend panel starts at this x (figure width 1200 less the panel's 280 pixels).
const LEGEND_X: f64 = 920.0;

/// Figures checked by what they draw: titles name the bicycle, every axis has a unit, legend
/// entries sit in the panel right of the plots and no data does, merged pairs have their own
/// colour over their speeds, sweep maps have a colour bar and contours, the 1-D band is
/// filled, end reasons are words.
#[test]
fn figures_draw_what_they_say() {
    let dir = scratch("figures");
    let svg = |args: &[&str], name: &str| -> String {
        let path = dir.join(name);
        let mut all: Vec<&str> = args.to_vec();
        all.extend(["--plot", path.to_str().unwrap()]);
        let o = bike(&all);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        std::fs::read_to_string(&path).unwrap()
    };
    let fisher = measured_files()
        .into_iter()
        .find(|f| f.ends_with("FisherBenchmark.txt"))
        .unwrap();
    let fisher = fisher.to_str().unwrap();
    let eig = svg(&["eig", "--bicycle", fisher], "eig.svg");
    let texts = svg_texts(&eig);
    let find = |texts: &[(f64, f64, String)], s: &str| {
        texts
            .iter()
            .find(|t| t.2.contains(s))
            .cloned()
            .unwrap_or_else(|| panic!("no {s:?} in {texts:?}"))
    };
    assert_eq!(
        find(&texts, "Eigenvalues of").2,
        "Eigenvalues of Fisher against forward speed"
    );
    find(&texts, "forward speed v [m/s]");
    find(&texts, "[1/s]");
    for entry in [
        "capsize-caster",
        "weave",
        "caster",
        "stable from 3.7981",
        // Fisher's file states its parameters' σ: the legend gives the speeds with theirs.
        "weave speed 3.7981 ± 0.0764",
        "speeds ± σ (first order)",
    ] {
        assert!(
            find(&texts, entry).0 >= LEGEND_X,
            "{entry} in the legend panel"
        );
    }
    // The merged pair's colour (purple) is drawn only over its speeds, 0.22 to 2.57 m/s:
    // the axis maps 0 to 10 m/s onto the pixels of the ticks "0.0" and "10.0".
    let tick = |t: &str| texts.iter().find(|x| x.2 == t && x.1 > 600.0).unwrap().0;
    let (p0, p10) = (tick("0.0"), tick("10.0"));
    let purple = svg_polylines(&eig, "#9467BD");
    assert!(
        !purple.iter().all(|l| l.iter().all(|p| p.0 >= LEGEND_X)),
        "purple curves drawn"
    );
    for line in purple.iter().filter(|l| l.iter().all(|p| p.0 < LEGEND_X)) {
        for &(x, _) in line {
            let v = (x - p0) / (p10 - p0) * 10.0;
            assert!(v > 0.2 - 0.02 && v < 2.6 + 0.02, "purple at {v} m/s");
        }
    }
    // No data in the legend panel: every data curve stays left of it.
    for colour in ["#1F77B4", "#D62728", "#2CA02C"] {
        let lines = svg_polylines(&eig, colour);
        assert!(
            lines
                .iter()
                .any(|l| l.len() > 10 && l.iter().all(|p| p.0 < LEGEND_X)),
            "{colour}"
        );
        assert!(
            lines
                .iter()
                .all(|l| l.iter().all(|p| p.0 < LEGEND_X) || l.len() == 2)
        );
    }
    // A 2-D sweep map: axes with units (the head angle in degrees), a colour bar with its unit,
    // weave and capsize contours with their levels.
    let map = svg(
        &[
            "sweep",
            "--bicycle",
            "road-bike",
            "--vary",
            "trail=0:0.12:0.01",
            "--vary",
            "head_angle=68deg:76deg:1deg",
        ],
        "map.svg",
    );
    let texts = svg_texts(&map);
    assert_eq!(
        find(&texts, "Critical speeds").2,
        "Critical speeds of road-bike against trail and head angle"
    );
    find(&texts, "trail [m]");
    find(&texts, "head angle [°]");
    find(&texts, "76.0");
    assert!(find(&texts, "width of the stable").0 >= LEGEND_X - 10.0);
    find(&texts, "speed range [m/s]");
    find(&texts, "weave speed contours [m/s]");
    find(&texts, "capsize speed contours [m/s]");
    assert!(
        svg_polylines(&map, "#1F77B4")
            .iter()
            .any(|l| l.iter().all(|p| p.0 < LEGEND_X))
    );
    // A 1-D sweep: the stable band is one filled polygon.
    let curves = svg(&["sweep", "--vary", "c=0:0.15:0.005"], "curves.svg");
    assert_eq!(
        curves.matches("fill=\"#BEE4BE\" points=").count(),
        1,
        "one band"
    );
    let texts = svg_texts(&curves);
    find(&texts, "trail c [m]");
    find(&texts, "forward speed [m/s]");
    assert_eq!(
        find(&texts, "Critical speeds").2,
        "Critical speeds of benchmark against trail c"
    );
    // A simulation names its end in words.
    let run = svg(&["sim", "--duration", "1", "--linear"], "run.svg");
    let texts = svg_texts(&run);
    assert_eq!(
        find(&texts, "Simulation of").2,
        "Simulation of benchmark, 1.000 s (ended by: end time)"
    );
    assert!(!run.contains("EndTime"));
    find(&texts, "time [s]");
    find(&texts, "lean [rad]");
    assert!(find(&texts, "linear model").0 >= LEGEND_X);
    // The steady turns.
    let turns = svg(&["turns", "families"], "turns.svg");
    let texts = svg_texts(&turns);
    assert!(find(&texts, "B-A (handlebar forward)").0 >= LEGEND_X);
    find(&texts, "arctan(front wheel speed / 4 m/s) [rad]");
    std::fs::remove_dir_all(&dir).unwrap();
}
