//! The hostile inputs of the trust issue, each through the exported functions as
//! JavaScript calls them (wasm32 under Node: `./build.sh test --only wasm-test-wasm`).

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use wasm_bindgen_test::wasm_bindgen_test as test;

use super::clinic::*;
use super::page::draw_args;
use super::page::tempering::*;
use super::page::trainer::*;
use crate::limits::{max_tempering_steps_per_call, MAX_WEIGHTS_BYTES};
use crate::registry::with;

/// The message of a refusal (the test fails if the call was not refused).
fn refused<T>(r: Result<T, JsError>) -> String {
    let e: JsValue = match r {
        Ok(_) => panic!("the call was not refused"),
        Err(e) => e.into(),
    };
    e.dyn_into::<js_sys::Error>()
        .map(|e| String::from(e.message()))
        .unwrap_or_else(|v| format!("not an Error: {v:?}"))
}

/// A JavaScript value from an expression (a test's hostile input).
fn js(expr: &str) -> JsValue {
    js_sys::Function::new_no_args(&format!("return ({expr});"))
        .call0(&JsValue::NULL)
        .expect("the test's expression runs")
}

fn obj(pairs: &[(&str, JsValue)]) -> JsValue {
    let o = js_sys::Object::new();
    for (k, v) in pairs {
        js_sys::Reflect::set(&o, &JsValue::from_str(k), v).expect("a plain object takes a field");
    }
    o.into()
}

fn memory_bytes() -> f64 {
    let memory: js_sys::WebAssembly::Memory = wasm_bindgen::memory().unchecked_into();
    memory
        .buffer()
        .unchecked_into::<js_sys::ArrayBuffer>()
        .byte_length() as f64
}

fn num(v: f64) -> JsValue {
    JsValue::from_f64(v)
}

/// A weights file is held to its limits before anything is allocated, and a refused file
/// leaves the clinic working.
#[test]
fn hostile_weights_files_are_refused_and_the_clinic_keeps_working() {
    let h = num(clinic_new(num(inloop_lab::BOOK_SEED as f64), num(0.05)).unwrap());
    let baked = clinic_baked_weights(JsValue::from_str("clinic")).unwrap();
    let name = JsValue::from_str("w.json");

    let deep = format!(
        "{{\"params\":{}1{}}}",
        "[".repeat(100_000),
        "]".repeat(100_000)
    );
    let e = refused(clinic_load_weights(h.clone(), deep.into(), name.clone()));
    assert!(e.contains("w.json") && e.contains("nesting"), "{e}");
    // The handle is not left borrowed: the next slider move works.
    clinic_set_sigma_hit(h.clone(), num(0.07)).unwrap();

    // 3e7 params: the text is refused by its length, before a byte is copied into wasm.
    let before = memory_bytes();
    let many = js("'{\"params\":[' + '0,'.repeat(3e7) + '0]}'");
    let e = refused(clinic_load_weights(h.clone(), many, name.clone()));
    assert!(e.contains(&format!("at most {MAX_WEIGHTS_BYTES}")), "{e}");
    assert!(
        memory_bytes() - before < 1e6,
        "memory grew by {}",
        memory_bytes() - before
    );
    // Within the size limit, more params than the widest page net has are refused too.
    let e = refused(clinic_load_weights(
        h.clone(),
        format!("{{\"params\":[{}0]}}", "0,".repeat(3000)).into(),
        name.clone(),
    ));
    assert!(e.contains("'params' has more than"), "{e}");

    let wide = baked.replace("\"hidden\":64", "\"hidden\":4096");
    let e = refused(clinic_load_weights(h.clone(), wide.into(), name.clone()));
    assert!(e.contains("hidden = 4096"), "{e}");

    clinic_load_weights(h.clone(), baked.into(), name).unwrap();
    assert!(clinic_snapshot(h.clone()).is_ok());
    clinic_free(h).unwrap();
}

/// Wrong types are refused with messages naming the argument; nothing is coerced.
#[test]
fn wrong_types_are_named() {
    let h = num(clinic_new(num(inloop_lab::BOOK_SEED as f64), num(0.05)).unwrap());
    let e = refused(clinic_load_row(h.clone(), num(5.0)));
    assert_eq!(e, "row id must be a string (got number)");
    let e = refused(clinic_baked_weights(js("{}")));
    assert_eq!(e, "baked model must be a string (got object)");
    clinic_free(h).unwrap();

    let e = refused(tempering_new(obj(&[("nParticle", num(100.0))])));
    assert!(e.contains("unknown field 'nParticle'"), "{e}");
    let e = refused(tempering_new(js("[1, 2]")));
    assert!(e.contains("tempering config") && e.contains("array"), "{e}");
    let e = refused(trainer_new(js("new Map([['seed', 1]])")));
    assert!(e.contains("trainer config") && e.contains("Map"), "{e}");
    let e = refused(trainer_new(obj(&[("seed", JsValue::from_str("3"))])));
    assert!(e.contains("'seed' must be a number (got string)"), "{e}");

    let t = num(trainer_new(obj(&[("steps", num(50.0))])).unwrap());
    // A boolean is required where the theme goes: 0.5 is not true.
    let canvas = JsValue::NULL;
    let e = refused(trainer_draw_loss(t.clone(), canvas, num(1.0), num(0.5)));
    assert!(e.contains("loss canvas"), "{e}");
    let e = refused(draw_args(&num(1.0), &num(0.5)).map_err(JsError::from));
    assert_eq!(e, "dark must be true or false (got number)");
    let e = refused(trainer_set_loss(t.clone(), num(1.0)));
    assert_eq!(e, "loss must be a string (got number)");
    let e = refused(trainer_step(t.clone(), JsValue::from_str("5")));
    assert_eq!(e, "epochs must be a number (got string)");
    trainer_free(t).unwrap();
}

/// Canvases and configs that throw, Proxies and freed handles are errors, never an
/// exception through Rust: after thousands of them the module still works.
#[test]
fn exceptions_never_cross_a_rust_frame() {
    // A canvas class, as a page has one, whose instances throw.
    js("globalThis.HTMLCanvasElement ??= class HTMLCanvasElement {}, 0");
    let throws_context = js("(() => { const c = new HTMLCanvasElement(); c.width = 30; c.height = 20; c.getContext = () => { throw new Error('no context'); }; return c; })()");
    let throws_width = js("(() => { const c = new HTMLCanvasElement(); Object.defineProperty(c, 'width', { get() { throw new Error('no width'); } }); return c; })()");
    let getter = js("({ get seed() { throw new Error('no seed'); } })");
    let proxy = js("new Proxy({}, { ownKeys() { throw new Error('no keys'); }, getPrototypeOf() { throw new Error('no prototype'); } })");
    let revoked =
        js("(() => { const r = Proxy.revocable({}, {}); r.revoke(); return r.proxy; })()");

    let t = num(trainer_new(obj(&[("steps", num(50.0))])).unwrap());
    let freed = num(trainer_new(JsValue::UNDEFINED).unwrap());
    trainer_free(freed.clone()).unwrap();
    for i in 0..3000 {
        let e = match i % 6 {
            0 => refused(trainer_draw_series(
                t.clone(),
                throws_context.clone(),
                num(1.0),
                JsValue::FALSE,
            )),
            1 => refused(trainer_draw_series(
                t.clone(),
                throws_width.clone(),
                num(1.0),
                JsValue::FALSE,
            )),
            2 => refused(trainer_new(getter.clone())),
            3 => refused(tempering_new(proxy.clone())),
            4 => refused(tempering_new(revoked.clone())),
            _ => refused(trainer_step(freed.clone(), num(1.0))),
        };
        let names = [
            "series canvas",
            "series canvas",
            "trainer config",
            "tempering config",
            "tempering config",
            "handle",
        ];
        assert!(e.contains(names[i % 6]), "{i}: {e}");
    }
    // No borrow was left set and no shadow stack leaked: the trainer still trains.
    trainer_step(t.clone(), num(5.0)).unwrap();
    assert!(trainer_snapshot(t.clone()).is_ok());
    trainer_free(t).unwrap();
}

/// In Node there is no window and no document: a draw on a stand-in canvas runs plotters
/// (its text measured by the context) without needing either, and with no canvas class at
/// all the canvas is refused.
#[test]
fn drawing_needs_no_window() {
    assert!(js("typeof window").as_string().as_deref() == Some("undefined"));
    let t = num(trainer_new(obj(&[("steps", num(50.0))])).unwrap());
    let plain = js("({ width: 300, height: 150, getContext() { return null; } })");
    let e = refused(trainer_draw_params(
        t.clone(),
        plain,
        num(1.0),
        JsValue::FALSE,
    ));
    assert!(
        e.contains("params canvas must be a <canvas> element"),
        "{e}"
    );

    let canvas = js(r#"(() => {
        class CanvasRenderingContext2D {
            constructor() { this.calls = 0; }
            measureText(t) { this.calls++; return { width: 6 * t.length, fontBoundingBoxAscent: 9, fontBoundingBoxDescent: 3 }; }
        }
        for (const m of ["fillRect", "strokeRect", "rect", "beginPath", "closePath", "moveTo", "lineTo", "arc", "stroke", "fill", "fillText", "save", "restore", "translate", "rotate"])
            CanvasRenderingContext2D.prototype[m] = function () { this.calls++; };
        globalThis.CanvasRenderingContext2D = CanvasRenderingContext2D;
        globalThis.HTMLCanvasElement ??= class HTMLCanvasElement {};
        const c = new HTMLCanvasElement();
        c.width = 320; c.height = 200;
        const ctx = new CanvasRenderingContext2D();
        c.getContext = () => ctx;
        c.ctx = ctx;
        return c;
    })()"#);
    trainer_draw_params(t.clone(), canvas.clone(), num(2.0), JsValue::TRUE).unwrap();
    trainer_draw_series(t.clone(), canvas.clone(), num(1.0), JsValue::FALSE).unwrap();
    let calls = js_sys::Reflect::get(
        &js_sys::Reflect::get(&canvas, &"ctx".into()).unwrap(),
        &"calls".into(),
    )
    .unwrap()
    .as_f64()
    .unwrap();
    assert!(calls > 50.0, "the charts made {calls} context calls");
    trainer_free(t).unwrap();
}

/// Work per call is bounded, and so are messages.
#[test]
fn work_and_messages_are_bounded() {
    let t = num(trainer_new(JsValue::UNDEFINED).unwrap());
    let max = trainer_max_epochs_per_call(t.clone()).unwrap();
    assert_eq!(max, crate::limits::max_epochs_per_call(1500) as f64);
    let e = refused(trainer_step(t.clone(), num(1e6)));
    assert!(
        e.contains("epochs = 1000000") && e.contains(&format!("{max}")),
        "{e}"
    );
    trainer_step(t.clone(), num(max)).unwrap();
    trainer_free(t).unwrap();

    let e = refused(tempering_new(obj(&[("nParticles", num(20_001.0))])));
    assert!(
        e.contains("tempering config field 'nParticles': particles = 20001"),
        "{e}"
    );
    let lab = num(tempering_new(obj(&[("nParticles", num(20_000.0))])).unwrap());
    assert_eq!(
        tempering_max_steps_per_call(lab.clone()).unwrap(),
        max_tempering_steps_per_call(20_000) as f64
    );
    let e = refused(tempering_step(lab.clone(), num(500.0)));
    assert!(e.contains("steps = 500"), "{e}");
    tempering_free(lab).unwrap();

    let h = num(clinic_new(num(inloop_lab::BOOK_SEED as f64), num(0.05)).unwrap());
    let long = js("'x'.repeat(2 ** 28)");
    let e = refused(clinic_load_row(h.clone(), long));
    assert!(e.len() < 200 && e.contains("268435456 characters"), "{e}");
    clinic_free(h).unwrap();
}

/// The points of every `<polyline>` in `svg` whose stroke is `color`, one list each.
fn polylines(svg: &str, color: &str) -> Vec<usize> {
    svg.lines()
        .filter(|l| l.starts_with("<polyline") && l.contains(&format!("stroke=\"{color}\"")))
        .map(|l| {
            let points = l.split("points=\"").nth(1).unwrap_or("");
            points
                .split('"')
                .next()
                .unwrap_or("")
                .split_whitespace()
                .count()
        })
        .collect()
}

/// The hex colour plotters-svg writes for a palette colour.
fn hex(c: plotters::style::RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

/// An SVG export is a whole document at the CSS size over the backing-pixel viewBox, drawn
/// from the same view model as the canvas (the loss curve has a point per history entry,
/// the map a dot per particle), measures its text with the canvas given and draws nothing
/// on it, and refuses a plot it does not have and a size out of the limits.
#[test]
fn svg_exports_draw_the_view_model() {
    let pal = crate::draw::palette(false);
    let t = num(trainer_new(obj(&[("steps", num(60.0))])).unwrap());
    trainer_step(t.clone(), num(7.0)).unwrap();
    let svg = trainer_svg(
        t.clone(),
        "loss".into(),
        JsValue::NULL,
        num(300.0),
        num(150.0),
        num(2.0),
        JsValue::FALSE,
    )
    .unwrap();
    assert!(
        svg.starts_with("<svg width=\"300\" height=\"150\" viewBox=\"0 0 600 300\""),
        "{}",
        &svg[..svg.len().min(120)]
    );
    assert!(svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains("evidence loss per step (nats)"));
    let history = with(&TRAINERS, &t, |vm| Ok(vm.history().len())).unwrap();
    assert!(history > 0);
    assert_eq!(polylines(&svg, &hex(pal.mean)), vec![history]);
    // The series plot: the filter mean over the whole 60-step log (shorter than the view's
    // window), then its legend glyph.
    let series = trainer_svg(
        t.clone(),
        "series".into(),
        JsValue::NULL,
        num(600.0),
        num(260.0),
        num(1.0),
        JsValue::FALSE,
    )
    .unwrap();
    let steps = 60.min(crate::draw::TRAINER_VIEW_STEPS);
    assert_eq!(polylines(&series, &hex(pal.mean)), vec![steps, 2]);
    assert!(series.contains("filter mean") && series.contains("state x_t over time"));
    let params = trainer_svg(
        t.clone(),
        "params".into(),
        JsValue::NULL,
        num(300.0),
        num(150.0),
        num(1.5),
        JsValue::TRUE,
    )
    .unwrap();
    assert!(params.starts_with("<svg width=\"300\" height=\"150\" viewBox=\"0 0 450 225\""));
    assert!(params.contains("r (process noise)") && params.trim_end().ends_with("</svg>"));

    // Text measured by the canvas given, and nothing drawn on it.
    let canvas = js(r#"(() => {
        class CanvasRenderingContext2D {
            constructor() { this.measured = 0; this.drawn = 0; }
            measureText(t) { this.measured++; return { width: 6 * t.length, fontBoundingBoxAscent: 9, fontBoundingBoxDescent: 3 }; }
        }
        for (const m of ["fillRect", "strokeRect", "rect", "beginPath", "closePath", "moveTo", "lineTo", "arc", "stroke", "fill", "fillText", "save", "restore", "translate", "rotate"])
            CanvasRenderingContext2D.prototype[m] = function () { this.drawn++; };
        globalThis.CanvasRenderingContext2D = CanvasRenderingContext2D;
        globalThis.HTMLCanvasElement ??= class HTMLCanvasElement {};
        const c = new HTMLCanvasElement();
        c.width = 640; c.height = 400;
        const ctx = new CanvasRenderingContext2D();
        c.getContext = () => ctx;
        c.ctx = ctx;
        return c;
    })()"#);
    let l = num(tempering_new(obj(&[("nParticles", num(200.0))])).unwrap());
    tempering_step(l.clone(), num(3.0)).unwrap();
    let map = tempering_svg(
        l.clone(),
        "map".into(),
        canvas.clone(),
        num(320.0),
        num(200.0),
        num(1.0),
        JsValue::FALSE,
    )
    .unwrap();
    let particles = map
        .lines()
        .filter(|l| {
            l.starts_with("<circle") && l.contains(&format!("fill=\"{}\"", hex(pal.particle)))
        })
        .count();
    assert_eq!(particles, 200);
    assert!(map.contains("step 3: estimate"));
    let ess = tempering_svg(
        l.clone(),
        "ess".into(),
        canvas.clone(),
        num(320.0),
        num(200.0),
        num(1.0),
        JsValue::TRUE,
    )
    .unwrap();
    assert_eq!(
        polylines(&ess, &hex(crate::draw::palette(true).mean)),
        vec![3, 2],
        "one observed-ESS point a step, then the legend's glyph"
    );
    let ctx = js_sys::Reflect::get(&canvas, &"ctx".into()).unwrap();
    let count = |k: &str| {
        js_sys::Reflect::get(&ctx, &k.into())
            .unwrap()
            .as_f64()
            .unwrap()
    };
    assert!(
        count("measured") >= 3.0,
        "the caption and the legend's two entries were not measured by the canvas: {}",
        count("measured")
    );
    assert_eq!(count("drawn"), 0.0, "the SVG export drew on the canvas");

    let e = refused(tempering_svg(
        l.clone(),
        "pit".into(),
        JsValue::NULL,
        num(320.0),
        num(200.0),
        num(1.0),
        JsValue::FALSE,
    ));
    assert!(
        e.contains("no plot called 'pit'") && e.contains("map, ess"),
        "{e}"
    );
    for (w, h) in [(0.0, 100.0), (f64::NAN, 100.0), (100.0, 1e9)] {
        let e = refused(tempering_svg(
            l.clone(),
            "ess".into(),
            JsValue::NULL,
            num(w),
            num(h),
            num(1.0),
            JsValue::FALSE,
        ));
        assert!(
            e.contains(if w == 100.0 { "cssHeight" } else { "cssWidth" }),
            "{e}"
        );
    }
    trainer_free(t).unwrap();
    tempering_free(l).unwrap();
}
