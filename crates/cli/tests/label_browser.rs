//! `tactile label` in a real browser (issue 9): headless Chromium driven through chromedriver
//! opens the tool, clicks two points on the mesh, presses A, and the labels file gains exactly
//! that pair; U takes it back; a reload resumes; N moves on to the next mesh. Skips with a note
//! when Chromium or chromedriver is missing.

mod label_support;

use label_support::*;
use rankings::Relation;
use serde_json::Value;

#[test]
fn label_in_the_browser_undo_reload_and_next_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let shape = ellipsoid(3);
    let ring = torus(32, 12);
    shape.write_obj(&dir.path().join("ellipsoid.obj"));
    ring.write_obj(&dir.path().join("ring.obj"));
    let labels = dir.path().join("labels.jsonl");
    let server = Server::start(
        &[
            "ellipsoid.obj",
            "ring.obj",
            "--modality",
            "grasp",
            "--units",
            "mm",
            "--goal",
            "3",
            "--worker",
            "tester",
            "--out",
            "labels.jsonl",
        ],
        dir.path(),
    );
    let browser = match Browser::start(1200, 800) {
        Ok(b) => b,
        Err(why) => {
            eprintln!("note: skipping the browser test: {why}");
            return;
        }
    };
    browser.goto(&server.url);
    browser.wait_for("window.tactileLabel && window.tactileLabel.ready");
    let rect = browser.js(
        "const c = document.getElementById('gl'); const r = c.getBoundingClientRect(); \
         return [r.left, r.top, c.clientWidth, c.clientHeight];",
    );
    let f = |i: usize| rect[i].as_f64().unwrap() as f32;
    let (left, top, w, h) = (f(0), f(1), f(2) as u32, f(3) as u32);

    // The page shows the question and the object's real size.
    let text = browser.js("return document.body.innerText;");
    let text = text.as_str().unwrap();
    assert!(text.contains("as a whole"), "{text}");
    assert!(text.contains("6.0 cm at its largest"), "{text}");

    // Click A, click B, take a look, press A.
    let (a, b) = two_apart(&clickable(&shape, w, h));
    browser.click(left + a.1, top + a.2);
    browser.wait_for("window.tactileLabel.sel.length === 1");
    browser.click(left + b.1, top + b.2);
    browser.wait_for("window.tactileLabel.sel.length === 2");
    let sel = browser.js("return window.tactileLabel.sel;");
    assert_eq!(sel, serde_json::json!([a.0, b.0]), "the picked vertices");
    let shot = browser.screenshot();
    std::fs::write(artefact("label-browser.png"), &shot).unwrap();
    let (sw, _, px) = decode_png(&shot);
    let at = |x: f32, y: f32| {
        let i = 4 * ((top + y).round() as usize * sw as usize + (left + x).round() as usize);
        (px[i] as i32, px[i + 1] as i32, px[i + 2] as i32)
    };
    // The markers' fill, beside their letters.
    for dx in [-8.0, 8.0] {
        let (r, g, bl) = at(a.1 + dx, a.2);
        assert!(
            r > 150 && g < 90 && bl < 90,
            "marker A is red: {:?}",
            (r, g, bl)
        );
        let (r, g, bl) = at(b.1 + dx, b.2);
        assert!(bl > 150 && r < 90, "marker B is blue: {:?}", (r, g, bl));
    }
    let (r, g, bl) = at(
        w as f32 / 2.0 + 0.3 * (a.1 - w as f32 / 2.0),
        h as f32 / 2.0,
    );
    assert!(
        r < 240 && (r - bl).abs() < 40 && (g - bl).abs() < 40,
        "grey shape: {:?}",
        (r, g, bl)
    );

    browser.key("a");
    browser.wait_for("window.tactileLabel.lastSaved && !window.tactileLabel.busy");
    let c = comparisons(&labels);
    assert_eq!(c.len(), 1, "{c:?}");
    assert_eq!((c[0].a, c[0].b, c[0].relation), (a.0, b.0, Relation::More));
    assert_eq!(c[0].mesh, "ellipsoid.obj");
    assert_eq!(c[0].modality, "grasp");
    assert_eq!(c[0].worker.as_deref(), Some("tester"));
    assert_eq!(c[0].source.as_deref(), Some("tool"));
    let sha = rankings::sha256_hex(&std::fs::read(dir.path().join("ellipsoid.obj")).unwrap());
    assert_eq!(c[0].sha256, sha);

    // U takes it back, durably, and gives the pair back to relabel: B this time.
    browser.key("u");
    browser.wait_for("window.tactileLabel.lastUndone && !window.tactileLabel.busy");
    assert_eq!(comparisons(&labels), vec![]);
    assert_eq!(std::fs::metadata(&labels).unwrap().len(), 0);
    browser.wait_for("window.tactileLabel.sel.length === 2");
    browser.key("b");
    browser.wait_for("window.tactileLabel.lastSaved.line === 1 && !window.tactileLabel.busy && window.tactileLabel.labels.length === 1");
    let c = comparisons(&labels);
    assert_eq!(c.len(), 1);
    assert_eq!((c[0].a, c[0].b, c[0].relation), (b.0, a.0, Relation::More));

    // A drag rotates the view instead of picking.
    browser.drag(left + w as f32 / 2.0, top + h as f32 / 2.0, 120.0, 40.0);
    browser.wait_for("window.tactileLabel.cam.eye[2] < 0.95");
    assert_eq!(
        browser.js("return window.tactileLabel.sel.length;"),
        Value::from(0)
    );

    // A reload resumes: the page finds the label in the file.
    browser.refresh();
    browser.wait_for("window.tactileLabel && window.tactileLabel.ready");
    assert_eq!(
        browser.js("return window.tactileLabel.mesh;"),
        Value::from(0)
    );
    assert_eq!(
        browser.js("return window.tactileLabel.labels.length;"),
        Value::from(1)
    );
    let counter = browser.js("return document.getElementById('counter').textContent;");
    assert!(
        counter.as_str().unwrap().contains("1 label here"),
        "{counter}"
    );

    // The next mesh: two points on the ring labelled the same.
    browser.key("n");
    browser.wait_for("window.tactileLabel.ready && window.tactileLabel.mesh === 1");
    let (a, b) = two_apart(&clickable(&ring, w, h));
    browser.click(left + a.1, top + a.2);
    browser.click(left + b.1, top + b.2);
    browser.wait_for("window.tactileLabel.sel.length === 2");
    browser.key("s");
    browser.wait_for("window.tactileLabel.lastSaved.mesh === 1 && !window.tactileLabel.busy");
    let c = comparisons(&labels);
    assert_eq!(c.len(), 2);
    assert_eq!(c[1].mesh, "ring.obj");
    assert_eq!((c[1].a, c[1].b, c[1].relation), (a.0, b.0, Relation::Same));
    std::fs::write(artefact("label-browser-ring.png"), browser.screenshot()).unwrap();
    drop(browser);
    server.kill();
}
