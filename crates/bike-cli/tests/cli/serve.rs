//! `bike serve`: the explorer's API answers what the CLI prints for the same input, refuses
//! bad input with its status and one line, and holds up under load.

use super::*;
use serde_json::{Value, json};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Stdio};

/// A running `bike serve --port 0`, stopped when dropped.
pub struct Server {
    child: Child,
    /// `host:port`.
    pub address: String,
}

impl Server {
    pub fn start(args: &[&str]) -> Server {
        let mut child = Command::new(env!("CARGO_BIN_EXE_bike"))
            .args(["serve", "--port", "0"])
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("bike serve starts");
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut line)
            .unwrap();
        let address = line
            .trim()
            .strip_prefix("serving on http://")
            .and_then(|a| a.strip_suffix('/'))
            .unwrap_or_else(|| panic!("first line: {line:?}"))
            .to_string();
        Server { child, address }
    }

    /// A request: `(status, body)`.
    pub fn request(&self, method: &str, path: &str, body: &[u8]) -> (u16, Vec<u8>) {
        let mut stream = TcpStream::connect(&self.address).unwrap();
        let head = format!(
            "{method} {path} HTTP/1.1\r\nHost: {}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
            self.address,
            body.len()
        );
        stream.write_all(head.as_bytes()).unwrap();
        // A refused body may be answered before it is all sent.
        let _ = stream.write_all(body);
        let mut reply = Vec::new();
        let _ = stream.read_to_end(&mut reply);
        let split = reply
            .windows(4)
            .position(|w| w == b"\r\n\r\n")
            .unwrap_or_else(|| panic!("no head in {:?}", String::from_utf8_lossy(&reply)));
        let head = String::from_utf8_lossy(&reply[..split]).to_string();
        let status = head.split_whitespace().nth(1).unwrap().parse().unwrap();
        let mut content = reply[split + 4..].to_vec();
        if head
            .to_ascii_lowercase()
            .contains("transfer-encoding: chunked")
        {
            content = unchunk(&content);
        }
        (status, content)
    }

    /// A JSON request: `(status, parsed body)`.
    pub fn post(&self, path: &str, body: &Value) -> (u16, Value) {
        let (status, bytes) = self.request("POST", path, body.to_string().as_bytes());
        let value = serde_json::from_slice(&bytes)
            .unwrap_or_else(|e| panic!("{path}: {e}: {}", String::from_utf8_lossy(&bytes)));
        (status, value)
    }
}

fn unchunk(mut data: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    loop {
        let line_end = data.windows(2).position(|w| w == b"\r\n").unwrap();
        let size =
            usize::from_str_radix(std::str::from_utf8(&data[..line_end]).unwrap().trim(), 16)
                .unwrap();
        data = &data[line_end + 2..];
        if size == 0 {
            return out;
        }
        out.extend_from_slice(&data[..size]);
        data = &data[size + 2..];
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn cli_json(args: &[&str]) -> Value {
    let o = bike(args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// Every endpoint on the benchmark, the road bike and a changed design answers exactly what
/// the CLI prints for the same input.
#[test]
fn the_api_answers_what_the_cli_prints() {
    let server = Server::start(&[]);
    let dir = scratch("serve-same");
    let design = dir.join("changed.toml");
    std::fs::write(
        &design,
        "name = \"changed\"\nwheelbase = 1.05\nhead_angle = \"71deg\"\nrider_mass = 90.0\n",
    )
    .unwrap();
    let design_path = design.to_str().unwrap();
    let changed = json!({"base": "road-bike", "design": {"name": "changed", "wheelbase": 1.05,
        "head_angle": "71deg", "rider_mass": 90.0}});
    for (spec, cli) in [
        (json!("benchmark"), "benchmark"),
        (json!("road-bike"), "road-bike"),
        (changed.clone(), design_path),
    ] {
        let (status, api) =
            server.post("/api/eig", &json!({"bicycle": spec, "speeds": "0:10:0.05"}));
        assert_eq!(status, 200, "{api}");
        let expect = cli_json(&[
            "eig",
            "--bicycle",
            cli,
            "--speeds",
            "0:10:0.05",
            "--format",
            "json",
        ]);
        assert_eq!(api, expect, "eig of {cli}");
        let (_, api) = server.post(
            "/api/sim",
            &json!({"bicycle": spec, "speed": 5.0, "lean_rate": 0.3, "duration": 2, "linear": true}),
        );
        let expect = cli_json(&[
            "sim",
            "--bicycle",
            cli,
            "--speed",
            "5",
            "--lean-rate",
            "0.3",
            "--duration",
            "2",
            "--linear",
            "--format",
            "json",
        ]);
        assert_eq!(api, expect, "sim of {cli}");
        let (_, api) = server.post(
            "/api/sweep",
            &json!({"bicycle": spec, "vary": ["c=0.04:0.1:0.02"], "speeds": "0:10:0.2"}),
        );
        let expect = cli_json(&[
            "sweep",
            "--bicycle",
            cli,
            "--vary",
            "c=0.04:0.1:0.02",
            "--speeds",
            "0:10:0.2",
            "--format",
            "json",
        ]);
        assert_eq!(api, expect, "sweep of {cli}");
        let (_, api) = server.post("/api/design", &json!({"bicycle": spec}));
        let params = cli_json(&["params", "show", "--bicycle", cli, "--format", "json"]);
        assert_eq!(api["bicycle"], params, "design of {cli}");
    }
    // Geometric names on designs, the handlebar reversed, and the families.
    let (_, api) = server.post(
        "/api/sweep",
        &json!({"bicycle": "road-bike", "vary": "head_angle=70deg:74deg:2deg"}),
    );
    let expect = cli_json(&[
        "sweep",
        "--bicycle",
        "road-bike",
        "--vary",
        "head_angle=70deg:74deg:2deg",
        "--format",
        "json",
    ]);
    assert_eq!(api, expect);
    let (_, api) = server.post(
        "/api/eig",
        &json!({"handlebar": "reversed", "speeds": "5:10:0.5"}),
    );
    let expect = cli_json(&[
        "eig",
        "--handlebar",
        "reversed",
        "--speeds",
        "5:10:0.5",
        "--format",
        "json",
    ]);
    assert_eq!(api, expect);
    let (_, api) = server.post(
        "/api/turns",
        &json!({"bicycle": "benchmark", "min_points": 200}),
    );
    let expect = cli_json(&[
        "turns",
        "families",
        "--min-points",
        "200",
        "--format",
        "json",
    ]);
    assert_eq!(api, expect);
    // A geometric name set as sweeps set it gives the sweep's bicycle.
    let (_, api) = server.post(
        "/api/eig",
        &json!({"bicycle": {"base": "road-bike", "set": {"trail": 0.07}}, "speeds": "0:10:0.01"}),
    );
    let (_, s) = server.post(
        "/api/sweep",
        &json!({"bicycle": "road-bike", "vary": "trail=0.07:0.07:0.01", "speeds": "0:10:0.01"}),
    );
    assert_eq!(api["weave_speed"], s["points"][0]["weave_speed"]);
    // The frequency response at a speed: the eigenvalues are those of /api/eig there.
    let (status, r) = server.post(
        "/api/response",
        &json!({"speed": 5.0, "frequencies": "0.1:100:50"}),
    );
    assert_eq!(status, 200, "{r}");
    assert_eq!(r["omega"].as_array().unwrap().len(), 50);
    let (_, e) = server.post("/api/eig", &json!({"speeds": "5:5:1"}));
    let mut ours: Vec<(f64, f64)> = r["eigenvalues"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect();
    let mut theirs: Vec<(f64, f64)> = e["eigenvalues"][0]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect();
    ours.sort_by(|a, b| a.partial_cmp(b).unwrap());
    theirs.sort_by(|a, b| a.partial_cmp(b).unwrap());
    for (a, b) in ours.iter().zip(&theirs) {
        assert!(
            (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12,
            "{a:?} {b:?}"
        );
    }
    // MCAP of a run, and the presets.
    let (status, bytes) = server.request(
        "POST",
        "/api/sim",
        json!({"duration": 1, "format": "mcap"})
            .to_string()
            .as_bytes(),
    );
    assert_eq!(status, 200);
    assert!(bytes.starts_with(b"\x89MCAP0\r\n"));
    let (status, bytes) = server.request("GET", "/api/presets", b"");
    assert_eq!(status, 200);
    let presets: Value = serde_json::from_slice(&bytes).unwrap();
    assert_eq!(presets["presets"].as_array().unwrap().len(), 4);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Every class of bad input answers its status and one line of JSON; the page and its
/// assets are served.
#[test]
fn bad_requests_are_answered_with_their_status_and_one_line() {
    let server = Server::start(&[]);
    let good = cli_json(&["params", "show", "--format", "json"]);
    let mut missing = good.clone();
    missing.as_object_mut().unwrap().remove("c");
    let mut not_a_number = good.clone();
    not_a_number["w"] = json!("wide");
    let cases: Vec<(&str, Vec<u8>, u16, &str)> = vec![
        (
            "/api/eig",
            json!({"bicycle": "penny"}).to_string().into(),
            400,
            "no preset named `penny`",
        ),
        (
            "/api/eig",
            json!({"bicycle": missing}).to_string().into(),
            400,
            "missing parameter `c`",
        ),
        (
            "/api/eig",
            json!({"bicycle": not_a_number}).to_string().into(),
            400,
            "`w` must be a number",
        ),
        (
            "/api/eig",
            b"{\"bicycle\": {\"w\": 1e999}}".to_vec(),
            400,
            "malformed JSON",
        ),
        (
            "/api/design",
            json!({"bicycle": {"base": "road-bike", "design": {"chainstay": 0.05}}})
                .to_string()
                .into(),
            400,
            "chainstay",
        ),
        (
            "/api/eig",
            json!({"speeds": "0:100:0.0001"}).to_string().into(),
            400,
            "limit of 100001",
        ),
        (
            "/api/sim",
            json!({"duration": 1000, "rate": 1000}).to_string().into(),
            400,
            "limit of 100000",
        ),
        (
            "/api/sim",
            json!({"steer_torque": "csv:/etc/passwd"})
                .to_string()
                .into(),
            400,
            "name files on the server",
        ),
        (
            "/api/sweep",
            json!({"vary": ["c=0:1:0.0001"], "speeds": "0:10:0.01"})
                .to_string()
                .into(),
            400,
            "limit",
        ),
        (
            "/api/eig",
            json!({"output": "/tmp/x"}).to_string().into(),
            400,
            "unknown option `output`",
        ),
        ("/api/eig", b"{bad".to_vec(), 400, "malformed JSON"),
        ("/api/eig", b"[1, 2]".to_vec(), 400, "must be a JSON object"),
        (
            "/api/eig",
            vec![b' '; 2 << 20],
            413,
            "larger than the limit",
        ),
        (
            "/api/response",
            json!({"frequencies": "10:1:5"}).to_string().into(),
            400,
            "frequencies",
        ),
        ("/api/nothing", b"{}".to_vec(), 404, "no such"),
    ];
    for (path, body, status, fragment) in cases {
        let (got, bytes) = server.request("POST", path, &body);
        let text = String::from_utf8_lossy(&bytes).to_string();
        assert_eq!(got, status, "{path}: {text}");
        let v: Value =
            serde_json::from_slice(&bytes).unwrap_or_else(|e| panic!("{path}: {e}: {text}"));
        let message = v["error"].as_str().unwrap_or_else(|| panic!("{path}: {v}"));
        assert!(
            message.contains(fragment),
            "{path}: {message:?} should mention {fragment:?}"
        );
        assert!(!message.contains('\n'));
    }
    for (path, kind) in [
        ("/", "text/html"),
        ("/assets/app.js", "javascript"),
        ("/assets/style.css", "text/css"),
    ] {
        let mut stream = TcpStream::connect(&server.address).unwrap();
        write!(
            stream,
            "GET {path} HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"
        )
        .unwrap();
        let mut reply = String::new();
        stream.read_to_string(&mut reply).unwrap();
        assert!(reply.starts_with("HTTP/1.1 200"), "{path}: {reply}");
        assert!(reply.to_ascii_lowercase().contains(kind), "{path}");
    }
}

/// The server listens on loopback by default, warns for another address, and Ctrl-C stops
/// it cleanly.
#[test]
fn serve_prints_its_address_and_stops_on_interrupt() {
    let mut server = Server::start(&[]);
    assert!(
        server.address.starts_with("127.0.0.1:"),
        "{}",
        server.address
    );
    let pid = server.child.id().to_string();
    assert!(
        Command::new("kill")
            .args(["-INT", &pid])
            .status()
            .unwrap()
            .success()
    );
    let status = server.child.wait().unwrap();
    assert!(status.success(), "{status:?}");
    let mut other = Server::start(&["--host", "0.0.0.0"]);
    let mut err = String::new();
    // The warning precedes the address line on stderr.
    let mut reader = BufReader::new(other.child.stderr.take().unwrap());
    reader.read_line(&mut err).unwrap();
    assert!(err.contains("warning: listening on 0.0.0.0"), "{err}");
}

/// 500 concurrent eigenvalue requests at the page's size (1,001 speeds), each for its own
/// bicycle, while a families request runs: every answer arrives, each is the answer to its
/// own request, and the latencies are reported.
#[test]
fn the_server_answers_every_request_under_load() {
    let server = std::sync::Arc::new(Server::start(&[]));
    let families = {
        let server = server.clone();
        std::thread::spawn(move || server.post("/api/turns", &json!({"bicycle": "benchmark"})))
    };
    std::thread::sleep(std::time::Duration::from_millis(100));
    let n = 500;
    let barrier = std::sync::Arc::new(std::sync::Barrier::new(n));
    let workers: Vec<_> = (0..n)
        .map(|i| {
            let (server, barrier) = (server.clone(), barrier.clone());
            std::thread::spawn(move || {
                let trail = 0.04 + 0.0001 * i as f64;
                let body = json!({"bicycle": {"base": "road-bike", "set": {"trail": trail}},
                                  "speeds": "0:10:0.01"});
                barrier.wait();
                let start = std::time::Instant::now();
                let (status, v) = server.post("/api/eig", &body);
                (i, trail, status, v, start.elapsed().as_secs_f64())
            })
        })
        .collect();
    let mut latencies = Vec::new();
    let mut answers = Vec::new();
    for w in workers {
        let (i, trail, status, v, t) = w.join().unwrap();
        assert_eq!(status, 200, "request {i}: {v}");
        // The answer is for this request's bicycle.
        assert!(
            (v["bicycle"]["c"].as_f64().unwrap() - trail).abs() < 1e-12,
            "request {i}"
        );
        assert_eq!(v["speeds"].as_array().unwrap().len(), 1001);
        latencies.push(t);
        answers.push((i, v));
    }
    let (status, f) = families.join().unwrap();
    assert_eq!(status, 200);
    assert_eq!(f["families"].as_array().unwrap().len(), 3);
    // A few answers again, one at a time: the same numbers.
    for (i, v) in answers.iter().step_by(97) {
        let trail = 0.04 + 0.0001 * *i as f64;
        let (_, again) = server.post(
            "/api/eig",
            &json!({"bicycle": {"base": "road-bike", "set": {"trail": trail}}, "speeds": "0:10:0.01"}),
        );
        assert_eq!(&again, v, "request {i}");
    }
    latencies.sort_by(f64::total_cmp);
    let pick = |q: f64| latencies[((latencies.len() - 1) as f64 * q) as usize] * 1e3;
    eprintln!(
        "500 concurrent /api/eig (1,001 speeds) with families running: p50 {:.1} ms, p95 {:.1} ms, max {:.1} ms",
        pick(0.5),
        pick(0.95),
        pick(1.0)
    );
    // One request at a time, as the page sends them while a slider moves.
    let mut single = Vec::new();
    for k in 0..50 {
        let body = json!({"bicycle": {"base": "road-bike", "set": {"trail": 0.05 + 0.001 * k as f64}},
                          "speeds": "0:10:0.01"});
        let start = std::time::Instant::now();
        let (status, _) = server.post("/api/eig", &body);
        assert_eq!(status, 200);
        single.push(start.elapsed().as_secs_f64() * 1e3);
    }
    single.sort_by(f64::total_cmp);
    eprintln!(
        "one slider request at a time: p50 {:.2} ms, p95 {:.2} ms",
        single[25], single[47]
    );
    assert!(single[47] < 50.0, "{single:?}");
}
