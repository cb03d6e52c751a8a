//! End to end: the built `carvec lsp` as a process, spoken to in JSON-RPC over stdio.
//!
//! initialize, initialized, garbage (not JSON, a broken header, an unknown method),
//! didOpen of a program with an error, its publishDiagnostics at the right range,
//! didChange that fixes it, empty diagnostics, shutdown and exit. Every wait has a
//! timeout and the child is killed on drop, so the test cannot hang.

use carvec::lsp::transport::{frame, read_frame};
use serde_json::{json, Value};
use std::io::{BufReader, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{channel, Receiver};
use std::time::{Duration, Instant};

const WAIT: Duration = Duration::from_secs(30);

struct Client {
    child: Child,
    stdin: Option<ChildStdin>,
    from_server: Receiver<Value>,
    /// Messages received while waiting for another one.
    backlog: Vec<Value>,
}

impl Drop for Client {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Client {
    fn start(args: &[&str]) -> Client {
        let mut child = Command::new(env!("CARGO_BIN_EXE_carvec"))
            .arg("lsp")
            .args(args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("carvec lsp starts");
        let stdout = child.stdout.take().expect("piped");
        let (tx, rx) = channel();
        std::thread::spawn(move || {
            let mut r = BufReader::new(stdout);
            while let Ok(Some(Ok(body))) = read_frame(&mut r) {
                let v: Value = serde_json::from_str(&body).expect("the server sends JSON");
                if tx.send(v).is_err() {
                    return;
                }
            }
        });
        let stdin = child.stdin.take();
        Client {
            child,
            stdin,
            from_server: rx,
            backlog: Vec::new(),
        }
    }

    /// The handshake: `initialize` (request `id`), its result, `initialized`; returns the
    /// server's capabilities.
    fn initialize(&mut self, id: i64) -> Value {
        self.send(json!({"id": id, "method": "initialize", "params": {"capabilities": {}}}));
        let init = self.expect("initialize result", |v| v["id"] == id);
        self.send(json!({"method": "initialized", "params": {}}));
        init["result"]["capabilities"].clone()
    }

    /// `shutdown` (request `id`), its response, then `exit`; returns the response.
    fn shut_down(&mut self, id: i64) -> Value {
        self.send(json!({"id": id, "method": "shutdown"}));
        let r = self.expect("shutdown result", |v| v["id"] == id);
        self.send(json!({"method": "exit"}));
        r
    }

    fn raw(&mut self, bytes: &[u8]) {
        let stdin = self.stdin.as_mut().expect("open");
        stdin
            .write_all(bytes)
            .and_then(|_| stdin.flush())
            .expect("server reads");
    }

    fn send(&mut self, msg: Value) {
        let mut msg = msg;
        msg["jsonrpc"] = json!("2.0");
        self.raw(&frame(&msg.to_string()));
    }

    /// The first message from the server that satisfies `pred` (others are kept for
    /// later calls).
    fn expect(&mut self, what: &str, pred: impl Fn(&Value) -> bool) -> Value {
        if let Some(i) = self.backlog.iter().position(&pred) {
            return self.backlog.remove(i);
        }
        let deadline = Instant::now() + WAIT;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.from_server.recv_timeout(left) {
                Ok(v) if pred(&v) => return v,
                Ok(v) => self.backlog.push(v),
                Err(_) => panic!("timed out waiting for {what}"),
            }
        }
    }

    fn diagnostics(&mut self, uri: &str, version: i64) -> Vec<Value> {
        let v = self.expect(&format!("diagnostics of version {version}"), |v| {
            v["method"] == "textDocument/publishDiagnostics"
                && v["params"]["uri"] == uri
                && v["params"]["version"] == version
        });
        v["params"]["diagnostics"]
            .as_array()
            .expect("a list")
            .clone()
    }
}

const URI: &str = "file:///nonexistent/e2e/board.carve";
const BROKEN: &str = "units mm\nlet w = 50mm\ncut line from (8, 7) to (8 + wdith, 7)\n";
const FIXED: &str = "units mm\nlet w = 50mm\ncut line from (8mm, 7mm) to (8mm + w, 7mm)\n";

#[test]
fn a_session_from_initialize_to_exit() {
    let mut c = Client::start(&["--motion-check", "off"]);
    let caps = c.initialize(1);
    assert_eq!(caps["textDocumentSync"]["change"], 1, "full sync: {caps}");
    assert_eq!(caps["positionEncoding"], "utf-16");

    // Garbage: a body that is not JSON, a header without a length, an unknown method,
    // a request whose parameters are not an object.
    c.raw(&frame("{this is not json"));
    c.expect("a parse error", |v| v["error"]["code"] == -32700);
    c.raw(b"Content-Type: nothing\r\n\r\n");
    c.send(json!({"id": 2, "method": "carvec/noSuchThing", "params": {}}));
    let e = c.expect("method not found", |v| v["id"] == 2);
    assert_eq!(e["error"]["code"], -32601);
    c.send(json!({"method": "textDocument/didOpen", "params": [1, 2, 3]}));

    c.send(
        json!({"method": "textDocument/didOpen", "params": {"textDocument": {
        "uri": URI, "languageId": "carve", "version": 1, "text": BROKEN}}}),
    );
    let d = c.diagnostics(URI, 1);
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!(d[0]["code"], "E0201");
    assert_eq!(d[0]["severity"], 1);
    let col = BROKEN
        .lines()
        .nth(2)
        .and_then(|l| l.find("wdith"))
        .expect("typo");
    assert_eq!(col, 29);
    assert_eq!(
        d[0]["range"],
        json!({"start": {"line": 2, "character": col}, "end": {"line": 2, "character": col + 5}})
    );
    assert!(d[0]["message"].as_str().unwrap_or("").contains("wdith"));

    c.send(json!({"method": "textDocument/didChange", "params": {
        "textDocument": {"uri": URI, "version": 2},
        "contentChanges": [{"text": FIXED}]}}));
    let d = c.diagnostics(URI, 2);
    assert!(d.is_empty(), "{d:?}");
    // A file changed on disk may be `use`d: the open document is analysed again.
    c.send(json!({"method": "workspace/didChangeWatchedFiles", "params": {"changes": []}}));
    assert!(c.diagnostics(URI, 2).is_empty());

    let r = c.shut_down(3);
    assert_eq!(r["result"], Value::Null);
    let deadline = Instant::now() + WAIT;
    let status = loop {
        if let Some(s) = c.child.try_wait().expect("wait") {
            break s;
        }
        assert!(Instant::now() < deadline, "the server did not exit");
        std::thread::sleep(Duration::from_millis(20));
    };
    assert!(status.success(), "{status}");
}

const DEEP: &str =
    "units mm\nworkpiece surface_z=-18.2 origin=(350, -90) heading=0deg size=(250, 180)\n\
                    limits max_depth=5.2mm\nset plane_offset=-5\ncut line from (8, 7) to (58, 7)\n";

/// The background motion check adds its diagnostics to the version it checked, and a
/// burst of changes ends with the newest version's diagnostics: published versions
/// never go back.
#[test]
fn motion_check_in_the_background_and_versions_never_go_back() {
    let mut c = Client::start(&[]);
    c.send(json!({"id": 1, "method": "textDocument/hover", "params": {}}));
    let e = c.expect("not initialised", |v| v["id"] == 1);
    assert_eq!(e["error"]["code"], -32002);
    c.initialize(2);
    c.send(
        json!({"method": "textDocument/didOpen", "params": {"textDocument": {
        "uri": URI, "languageId": "carve", "version": 1, "text": DEEP}}}),
    );
    assert!(
        c.diagnostics(URI, 1).is_empty(),
        "front end and adapt are clean"
    );
    let d = c.diagnostics(URI, 1);
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!(d[0]["code"], "E0711");
    assert_eq!(d[0]["range"]["start"], json!({"line": 4, "character": 0}));

    for version in 2..=6 {
        let text = if version < 6 {
            DEEP.replace("5.2mm", &format!("5.{version}mm"))
        } else {
            DEEP.replace("5.2mm", "8mm")
        };
        c.send(json!({"method": "textDocument/didChange", "params": {
            "textDocument": {"uri": URI, "version": version},
            "contentChanges": [{"text": text}]}}));
    }
    let mut newest = 0;
    let deadline = Instant::now() + Duration::from_secs(3);
    let mut last = Vec::new();
    while let Ok(v) = c
        .from_server
        .recv_timeout(deadline.saturating_duration_since(Instant::now()))
    {
        if v["method"] != "textDocument/publishDiagnostics" {
            continue;
        }
        let version = v["params"]["version"].as_i64().expect("versioned");
        assert!(version >= newest, "version {version} after {newest}");
        newest = version;
        last = v["params"]["diagnostics"].as_array().expect("list").clone();
    }
    assert_eq!(newest, 6);
    assert!(last.is_empty(), "{last:?}");
    c.shut_down(3);
}

const FEATURES: &str = "units mm\n/// Two strokes.\npattern pair(length=50mm) {\n  cut line from (8, 7) to (8mm + length, 7)\n  cut line from (8, 20) to (8mm + length, 20)\n}\npair()\n";

/// Every wired request answers over the wire, also for positions out of range, and
/// malformed parameters get `InvalidParams`.
#[test]
fn editor_requests_over_the_wire() {
    let mut c = Client::start(&["--motion-check", "off"]);
    let caps = c.initialize(1);
    for cap in [
        "hoverProvider",
        "definitionProvider",
        "documentSymbolProvider",
        "completionProvider",
        "semanticTokensProvider",
    ] {
        assert!(!caps[cap].is_null(), "{cap} advertised: {caps}");
    }
    c.send(
        json!({"method": "textDocument/didOpen", "params": {"textDocument": {
        "uri": URI, "languageId": "carve", "version": 1, "text": FEATURES}}}),
    );
    let at = |line: u32, character: u32| json!({"textDocument": {"uri": URI}, "position": {"line": line, "character": character}});
    c.send(json!({"id": 10, "method": "textDocument/hover", "params": at(6, 1)}));
    c.send(json!({"id": 11, "method": "textDocument/definition", "params": at(6, 1)}));
    c.send(json!({"id": 12, "method": "textDocument/documentSymbol", "params": {"textDocument": {"uri": URI}}}));
    c.send(json!({"id": 13, "method": "textDocument/completion", "params": at(6, 5)}));
    c.send(json!({"id": 14, "method": "textDocument/semanticTokens/full", "params": {"textDocument": {"uri": URI}}}));
    c.send(json!({"id": 15, "method": "textDocument/hover", "params": at(999, 999)}));
    c.send(json!({"id": 16, "method": "textDocument/hover", "params": {"textDocument": {"uri": URI}, "position": "nowhere"}}));
    c.send(json!({"id": 17, "method": "textDocument/hover", "params": {"textDocument": {"uri": "file:///not/open.carve"}, "position": {"line": 0, "character": 0}}}));

    let hover = c.expect("hover", |v| v["id"] == 10);
    let text = hover["result"]["contents"]["value"].as_str().unwrap_or("");
    assert!(text.contains("pair"), "{hover}");
    let def = c.expect("definition", |v| v["id"] == 11);
    assert_eq!(def["result"]["uri"], URI, "{def}");
    assert_eq!(def["result"]["range"]["start"]["line"], 2, "{def}");
    let syms = c.expect("symbols", |v| v["id"] == 12);
    assert!(
        syms["result"].as_array().is_some_and(|s| !s.is_empty()),
        "{syms}"
    );
    let comp = c.expect("completion", |v| v["id"] == 13);
    assert!(
        comp["result"]["items"]
            .as_array()
            .is_some_and(|i| !i.is_empty()),
        "{comp}"
    );
    assert_eq!(comp["result"]["isIncomplete"], false, "{comp}");
    let toks = c.expect("semantic tokens", |v| v["id"] == 14);
    let data = toks["result"]["data"].as_array().expect("tokens");
    assert!(!data.is_empty() && data.len() % 5 == 0, "{toks}");
    let far = c.expect("hover out of range", |v| v["id"] == 15);
    assert!(far.get("error").is_none(), "{far}");
    let bad = c.expect("invalid params", |v| v["id"] == 16);
    assert_eq!(bad["error"]["code"], -32602, "{bad}");
    let closed = c.expect("hover of a document that is not open", |v| v["id"] == 17);
    assert_eq!(closed["result"], Value::Null);

    c.shut_down(3);
}

/// A program whose analysis takes a while (seconds, not milliseconds): many distinct
/// cuts to recognise and adapt.
fn slow_program() -> String {
    (0..30_000)
        .map(|i| {
            let (x, y) = (10 + i % 200, 10 + (i / 200) % 150);
            format!(
                "cut line from ({x}, {y}) to ({}.{}, {})\n",
                x + 30,
                i % 7,
                y + 2
            )
        })
        .collect()
}

fn open(c: &mut Client, uri: &str, text: &str) {
    c.send(
        json!({"method": "textDocument/didOpen", "params": {"textDocument": {
        "uri": uri, "languageId": "carve", "version": 1, "text": text}}}),
    );
}

/// A hover on line 2, column 35: the `w` of [`FIXED`].
fn hover(c: &mut Client, id: i64, uri: &str) {
    c.send(json!({"id": id, "method": "textDocument/hover", "params": {
        "textDocument": {"uri": uri}, "position": {"line": 2, "character": 35}}}));
}

/// One document's long analysis holds up neither another document's analysis nor its
/// requests: the small document is analysed and its hover answered while the large
/// one is still being analysed (its diagnostics come last). The order of the replies
/// shows it; no clock is read.
#[test]
fn a_large_document_does_not_starve_a_small_one() {
    const SLOW: &str = "file:///nonexistent/e2e/slow.carve";
    let mut c = Client::start(&["--motion-check", "off"]);
    c.initialize(1);
    open(&mut c, SLOW, &slow_program());
    open(&mut c, URI, FIXED);
    hover(&mut c, 2, URI);
    let mut order = Vec::new();
    while order.len() < 3 {
        let v = c.expect("replies", |_| true);
        if v["id"] == 2 {
            assert!(v["result"]["contents"]["value"].is_string(), "{v}");
            order.push("hover small");
        } else if v["method"] == "textDocument/publishDiagnostics" {
            order.push(if v["params"]["uri"] == SLOW {
                "large analysed"
            } else {
                "small analysed"
            });
        }
    }
    // The hover goes out from the lane, the diagnostics through the protocol thread:
    // either may come first, both before the large document's.
    assert_eq!(order[2], "large analysed", "{order:?}");
    c.shut_down(3);
}

/// `$/cancelRequest` for a request still waiting for its document's analysis is
/// answered at once with `RequestCancelled` (-32800), and only once; a later request
/// is answered normally after the analysis.
#[test]
fn a_waiting_request_can_be_cancelled() {
    const SLOW: &str = "file:///nonexistent/e2e/slow.carve";
    let mut c = Client::start(&["--motion-check", "off"]);
    c.initialize(1);
    open(&mut c, SLOW, &slow_program());
    hover(&mut c, 2, SLOW);
    c.send(json!({"method": "$/cancelRequest", "params": {"id": 2}}));
    let first = c.expect("a reply", |v| {
        v["id"] == 2 || v["method"] == "textDocument/publishDiagnostics"
    });
    assert_eq!(first["error"]["code"], -32800, "{first}");
    hover(&mut c, 3, SLOW);
    let later = c.expect("the later hover", |v| v["id"] == 3);
    assert!(later.get("error").is_none(), "{later}");
    // The cancelled request got no second reply.
    assert!(!c.backlog.iter().any(|v| v["id"] == 2), "{:?}", c.backlog);
    c.shut_down(4);
}

/// Applies LSP text edits (ASCII text: a character is a byte) to `text`.
fn apply_edits(text: &str, edits: &Value) -> String {
    let starts: Vec<usize> = std::iter::once(0)
        .chain(text.match_indices('\n').map(|(i, _)| i + 1))
        .collect();
    let at = |p: &Value| {
        let line = p["line"].as_u64().expect("line") as usize;
        let ch = p["character"].as_u64().expect("character") as usize;
        starts.get(line).map_or(text.len(), |s| s + ch)
    };
    let mut edits: Vec<(usize, usize, String)> = edits
        .as_array()
        .expect("a list of edits")
        .iter()
        .map(|e| {
            let r = &e["range"];
            (
                at(&r["start"]),
                at(&r["end"]),
                e["newText"].as_str().expect("text").to_string(),
            )
        })
        .collect();
    edits.sort();
    let mut out = String::new();
    let mut pos = 0;
    for (s, e, t) in edits {
        assert!(s >= pos, "overlapping edits");
        out.push_str(&text[pos..s]);
        out.push_str(&t);
        pos = e;
    }
    out.push_str(&text[pos..]);
    out
}

#[test]
fn formatting_over_the_wire() {
    const MESSY: &str =
        "units mm\nlet   w=50mm // width\ncut line from (8,7) to (8+w,7)\n\n\n\nlet h=2mm\n";
    let mut c = Client::start(&["--motion-check", "off"]);
    let caps = c.initialize(1);
    assert_eq!(caps["documentFormattingProvider"], true, "{caps}");
    assert_eq!(caps["documentRangeFormattingProvider"], true, "{caps}");
    open(&mut c, URI, MESSY);
    let doc = json!({"uri": URI});
    let options = json!({"tabSize": 2, "insertSpaces": true});
    c.send(json!({"id": 20, "method": "textDocument/formatting", "params": {"textDocument": doc, "options": options}}));
    let range = json!({"start": {"line": 2, "character": 0}, "end": {"line": 2, "character": 5}});
    c.send(json!({"id": 21, "method": "textDocument/rangeFormatting", "params": {"textDocument": doc, "range": range, "options": options}}));
    let whole = c.expect("formatting", |v| v["id"] == 20);
    let want = carvec::syntax::format::format(MESSY).expect("parses");
    assert_eq!(apply_edits(MESSY, &whole["result"]), want, "{whole}");
    let part = c.expect("range formatting", |v| v["id"] == 21);
    assert_eq!(
        apply_edits(MESSY, &part["result"]),
        "units mm\nlet   w=50mm // width\ncut line from (8, 7) to (8 + w, 7)\n\n\n\nlet h=2mm\n",
        "{part}"
    );
    // A document with a syntax error is not formatted.
    c.send(json!({"method": "textDocument/didChange", "params": {
        "textDocument": {"uri": URI, "version": 2},
        "contentChanges": [{"text": "let w = (\n"}]}}));
    c.send(json!({"id": 22, "method": "textDocument/formatting", "params": {"textDocument": doc, "options": options}}));
    let refused = c.expect("formatting of a broken document", |v| v["id"] == 22);
    assert_eq!(refused["result"], Value::Null, "{refused}");
    c.shut_down(3);
}
