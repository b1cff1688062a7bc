//! UI tests of the explorer through `egui_kittest`, egui's own harness: the app runs frame by
//! frame without a window, widgets are found in its AccessKit tree by label and role, and
//! clicks and edits are real input events (pointer, AccessKit actions).
//!
//! The app runs its real solver thread on fast settings (rigid kinematics, the linear
//! stand-in mesh model); a finished sweep is fed in as the worker's message so that no test
//! waits for a sweep. These tests draw nothing and need no graphics adapter.
//!
//! The last test draws the window through wgpu (a software adapter such as lavapipe is
//! enough) and saves it with the export panel's screenshot button. Without an adapter it prints
//! `SKIPPED explorer UI test …` and passes, unless `GEARSCOPE_REQUIRE_GPU_TESTS=1` (CI).
// These tests need egui_kittest, which the `ui-tests` feature brings (scripts/test.sh turns it
// on); without it the file holds only the notice below.
#![cfg_attr(not(feature = "ui-tests"), allow(unused))]

#[cfg(not(feature = "ui-tests"))]
#[test]
fn explorer_ui_tests_are_skipped_without_the_ui_tests_feature() {
    use std::io::Write as _;
    let _ = writeln!(
        std::io::stderr(),
        "SKIPPED explorer UI tests (tests/explorer_ui.rs): build with `--features ui-tests` \
         (scripts/test.sh does)"
    );
    assert_ne!(
        std::env::var("GEARSCOPE_REQUIRE_GPU_TESTS").as_deref(),
        Ok("1"),
        "the explorer UI tests are mandatory here: run with --features ui-tests"
    );
}

#[cfg(feature = "ui-tests")]
mod ui {

    use eframe::egui;
    use egui::accesskit::Role;
    use egui_kittest::kittest::{NodeT, Queryable};
    use egui_kittest::{Harness, Node};
    use gearscope::analysis::events::{ContactEvent, EventKind};
    use gearscope::analysis::sweep::SweepRow;
    use gearscope::app::explorer::{ExploreOptions, ExplorerApp};
    use gearscope::app::plot_tabs::PlotTab;
    use gearscope::app::worker::{ModelChoice, RunMode, WorkerEvent};
    use gearscope::Params;
    use std::path::Path;
    use std::time::{Duration, Instant};

    /// Prints past the test harness's output capture, so `cargo test` shows what was skipped.
    macro_rules! skipped_note {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($t)*);
    }};
}

    /// Longest wait for the solver thread (a kinematic run takes well under a second in release,
    /// a few seconds in a debug build on a busy machine).
    const SOLVER_TIMEOUT: Duration = Duration::from_secs(180);

    /// Fast run settings: rigid kinematics at 1000 rpm on the linear stand-in model.
    fn fast_options(plot: PlotTab) -> ExploreOptions {
        ExploreOptions {
            mode: Some(RunMode::Kinematic),
            model: Some(ModelChoice::Linear {
                pair_stiffness: 2e8,
            }),
            rpm: Some(1000.0),
            plot: Some(plot),
            ..ExploreOptions::default()
        }
    }

    /// The harness: a 1280 × 800 window. Missing glyphs are not allowed: every label must be drawn
    /// with a glyph the font has (egui's default fonts lack arrows and the warning sign, so the
    /// labels use words).
    fn builder() -> egui_kittest::HarnessBuilder<ExplorerApp> {
        Harness::builder().with_size(egui::vec2(1280.0, 800.0))
    }

    fn harness_for(app: ExplorerApp) -> Harness<'static, ExplorerApp> {
        builder().build_ui_state(|ui, app: &mut ExplorerApp| app.show(ui), app)
    }

    fn explorer(plot: PlotTab) -> Harness<'static, ExplorerApp> {
        harness_for(ExplorerApp::with_renderer(
            None,
            || {},
            Params::default(),
            &fast_options(plot),
        ))
    }

    /// Steps the harness until `done` holds (the solver thread answers in the background).
    fn step_until(
        h: &mut Harness<'_, ExplorerApp>,
        what: &str,
        done: impl Fn(&Harness<'_, ExplorerApp>) -> bool,
    ) {
        let start = Instant::now();
        while !done(h) {
            assert!(
                start.elapsed() < SOLVER_TIMEOUT,
                "no {what} within {SOLVER_TIMEOUT:?}"
            );
            h.step();
            std::thread::sleep(Duration::from_millis(10));
        }
    }

    /// Waits for the first (kinematic) run: its description shows in the status line.
    fn wait_for_kinematic_run(h: &mut Harness<'_, ExplorerApp>) {
        step_until(h, "kinematic run", |h| {
            h.query_by_label_contains("geometry and contact search")
                .is_some()
        });
    }

    /// Opens a collapsed section of the side panel.
    fn open_section(h: &mut Harness<'_, ExplorerApp>, name: &str) {
        h.get_by_label(name).click();
        h.run_steps(3);
    }

    /// The number field of a labelled row: the widget named by the label (`labelled_by`), or else
    /// the first spin button after the label among its siblings (a grid row: label, value, unit).
    fn field<'t>(h: &'t Harness<'_, ExplorerApp>, label: &'t str) -> Node<'t> {
        let node = h.get_by_label(label);
        if node.accesskit_node().role() == Role::SpinButton {
            return node;
        }
        let id = node.accesskit_node().id();
        let parent = node.parent().expect("a label inside a layout");
        parent
            .children()
            .skip_while(|n| n.accesskit_node().id() != id)
            .find(|n| n.accesskit_node().role() == Role::SpinButton)
            .unwrap_or_else(|| panic!("no number field after the label {label:?}"))
    }

    fn button<'t>(h: &'t Harness<'_, ExplorerApp>, label: &'t str) -> Node<'t> {
        h.get_by_role_and_label(Role::Button, label)
    }

    /// Clicks the button through AccessKit (as a screen reader would), which reaches it also where
    /// the side panel has scrolled it out of view.
    fn press(h: &mut Harness<'_, ExplorerApp>, label: &str) {
        button(h, label).click_accesskit();
        h.run_steps(3);
    }

    /// Whether some widget shows `text` (in its name or its value, e.g. a combo box's choice).
    fn shows(h: &Harness<'_, ExplorerApp>, text: &str) -> bool {
        h.query_by(|n| {
            n.label().is_some_and(|l| l.contains(text))
                || n.value().is_some_and(|v| v.contains(text))
        })
        .is_some()
    }

    fn is_enabled(node: &Node<'_>) -> bool {
        !node.accesskit_node().is_disabled()
    }

    /// A sweep with one resonance: peak-to-peak forces of a damped single-degree-of-freedom
    /// response, largest at `peak_rpm` (the shape is arbitrary; only its maximum matters here).
    fn resonant_sweep(peak_rpm: f64) -> Vec<SweepRow> {
        (0..=128)
            .map(|i| {
                let rpm = 600.0 + 50.0 * f64::from(i);
                let r = (rpm - peak_rpm) / 150.0;
                let pp = 200.0 + 1800.0 / (1.0 + r * r);
                SweepRow {
                    rpm,
                    pinion_normal_pp_n: pp,
                    pinion_frictional_pp_n: 0.05 * pp,
                    gear_normal_pp_n: 0.9 * pp,
                    gear_frictional_pp_n: 0.045 * pp,
                    max_tooth_force_n: 8000.0 + pp,
                    converged: true,
                    cycles: 40,
                    mean_rpm: rpm,
                    contact_loss_fraction: 0.0,
                    min_back_flank_clearance_m: 1e-4,
                }
            })
            .collect()
    }

    #[test]
    fn clicking_a_sweep_peak_jumps_the_live_view_to_that_speed() {
        let mut h = explorer(PlotTab::Sweep);
        let rows = resonant_sweep(3150.0);
        h.state_mut().handle_worker_event(WorkerEvent::SweepDone {
            rows: rows.clone(),
            cancelled: false,
            critical_speeds: Vec::new(),
        });
        // Two frames: the plot's automatic bounds take the new rows, then the transform is kept.
        h.run_steps(2);
        assert!(h.query_by_label("129 speeds").is_some(), "sweep message");
        let peak = rows
            .iter()
            .max_by(|a, b| a.pinion_normal_pp_n.total_cmp(&b.pinion_normal_pp_n))
            .expect("rows");
        assert_eq!(peak.rpm, 3150.0);
        let at = h
            .state()
            .sweep_panel()
            .screen_position(peak.rpm, peak.pinion_normal_pp_n)
            .expect("the sweep plot was drawn");
        // A click: press and release on the peak without moving.
        h.hover_at(at);
        h.step();
        h.drag_at(at);
        h.step();
        h.drop_at(at);
        h.run_steps(3);
        // The run panel now asks for that speed (rounded to 10 rpm) with the dynamic solver.
        let speed = field(&h, "speed [rpm]").accesskit_node().numeric_value();
        assert_eq!(speed, Some(3150.0));
        assert!(
            shows(&h, "dynamic steady state"),
            "the dynamic solver is chosen"
        );
        // … and the solver thread was given that run: its status says so.
        step_until(&mut h, "steady-state run at 3150 rpm", |h| {
            h.query_by_label_contains("steady state at 3150 rpm")
                .is_some()
        });
    }

    #[test]
    fn an_invalid_parameter_is_marked_and_apply_stays_disabled() {
        let mut h = explorer(PlotTab::ToothForces);
        open_section(&mut h, "Parameters");
        assert!(!is_enabled(&button(&h, "Apply")), "nothing edited yet");
        // A negative module [mm].
        field(&h, "module m").set_value_accesskit(-5.0);
        h.run_steps(3);
        let module = field(&h, "module m");
        assert_eq!(module.accesskit_node().numeric_value(), Some(-5.0));
        let why = module.accesskit_node().description().unwrap_or_default();
        assert!(
            why.contains("geometry.module_mm"),
            "the field's tooltip names its key: {why:?}"
        );
        assert!(h.query_by_label_contains("Not applied").is_some());
        button(&h, "Apply").scroll_to_me();
        h.run_steps(2);
        let apply = button(&h, "Apply");
        assert!(!is_enabled(&apply), "Apply must stay disabled");
        apply.click();
        h.run_steps(3);
        // The parameters in use are unchanged: what Save writes has the paper's module.
        let dir = tempfile::tempdir().expect("tempdir");
        let saved = dir.path().join("in_use.toml");
        set_toml_path(&mut h, &saved);
        press(&mut h, "Save");
        let in_use = gearscope::config::load(&saved).expect("saved file loads");
        assert_eq!(in_use.geometry.module, Params::default().geometry.module);
        // A valid module clears the mark and enables Apply (the check above can fail).
        field(&h, "module m").set_value_accesskit(4.5);
        h.run_steps(3);
        assert!(field(&h, "module m")
            .accesskit_node()
            .description()
            .is_none());
        assert!(is_enabled(&button(&h, "Apply")));
    }

    /// The parameter panel's TOML path field (found by its current text, the path shown).
    fn set_toml_path(h: &mut Harness<'_, ExplorerApp>, path: &Path) {
        let field = h
            .query_by(|n| {
                n.role() == Role::TextInput && n.value().is_some_and(|v| v.ends_with(".toml"))
            })
            .expect("the TOML path field");
        field.set_text_value_accesskit(&path.display().to_string());
        h.run_steps(2);
    }

    /// Leaves of a serialised value, by dotted path.
    fn leaves(prefix: &str, v: &serde_json::Value, out: &mut Vec<(String, serde_json::Value)>) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, v) in m {
                    leaves(&format!("{prefix}{k}."), v, out);
                }
            }
            _ => out.push((prefix.trim_end_matches('.').to_string(), v.clone())),
        }
    }

    fn param_leaves(p: &Params) -> Vec<(String, serde_json::Value)> {
        let mut out = Vec::new();
        leaves(
            "",
            &serde_json::to_value(p).expect("params serialise"),
            &mut out,
        );
        out
    }

    /// The paper's configuration with every value changed: floats × 1.02 (0 → 0.05), integers + 1,
    /// the plane model swapped, relief shapes swapped; each gear's per-tooth lists get one value
    /// per (changed) tooth and its measured profile a CSV written into `dir`. Written in the
    /// config's own keys and units.
    fn every_key_changed(dir: &Path) -> String {
        let text = gearscope::config::to_toml(&Params::default()).expect("to_toml");
        let mut table: toml::Table = text.parse().expect("config parses");
        fn change(v: &mut toml::Value) {
            match v {
                toml::Value::Float(x) => *x = if *x == 0.0 { 0.05 } else { *x * 1.02 },
                toml::Value::Integer(n) => *n += 1,
                toml::Value::String(s) if s == "plane_strain" => *s = "plane_stress".into(),
                toml::Value::String(s) if s == "plane_stress" => *s = "plane_strain".into(),
                toml::Value::String(s) if s == "linear" => *s = "parabolic".into(),
                toml::Value::Table(t) => t.iter_mut().for_each(|(_, v)| change(v)),
                // Per-tooth lists and the profile file: set per gear below.
                toml::Value::Array(_) | toml::Value::String(_) => {}
                other => panic!("a config value this test cannot change: {other:?}"),
            }
        }
        table.iter_mut().for_each(|(_, v)| change(v));
        for who in ["pinion", "gear"] {
            let gear = table[who].as_table_mut().expect("gear table");
            let teeth = gear["teeth"].as_integer().expect("teeth");
            let csv = dir.join(format!("{who}_profile.csv"));
            std::fs::write(&csv, "roll_length_mm,deviation_um\n5,0\n15,1.5\n28,3\n").expect("csv");
            let m = gear["modification"]
                .as_table_mut()
                .expect("modification table");
            for (key, step) in [("pitch_deviations_um", 0.25), ("flank_offsets_um", 0.5)] {
                let values = (0..teeth).map(|k| toml::Value::Float(step * (k % 4) as f64));
                m.insert(key.into(), toml::Value::Array(values.collect()));
            }
            let path = csv.to_str().expect("utf-8 path").to_string();
            m.insert("profile_deviation_csv".into(), toml::Value::String(path));
        }
        toml::to_string(&table).expect("toml")
    }

    #[test]
    fn loading_then_saving_a_toml_round_trips_every_field() {
        let dir = tempfile::tempdir().expect("tempdir");
        let loaded_path = dir.path().join("changed.toml");
        let saved_path = dir.path().join("saved.toml");
        std::fs::write(&loaded_path, every_key_changed(dir.path())).expect("write");
        let expected = gearscope::config::load(&loaded_path).expect("the changed file is valid");
        // Every field of the file differs from the paper's (so a field the panel dropped shows).
        for ((key, a), (_, b)) in param_leaves(&expected)
            .iter()
            .zip(param_leaves(&Params::default()))
        {
            assert_ne!(*a, b, "{key} did not change");
        }

        let mut h = explorer(PlotTab::ToothForces);
        open_section(&mut h, "Parameters");
        set_toml_path(&mut h, &loaded_path);
        press(&mut h, "Load");
        assert!(
            is_enabled(&button(&h, "Apply")),
            "loaded values are valid and new"
        );
        press(&mut h, "Apply");
        set_toml_path(&mut h, &saved_path);
        press(&mut h, "Save");

        let saved = gearscope::config::load(&saved_path).expect("the saved file loads");
        // Each value goes SI → config units → SI once more than `expected` did: one rounding
        // of a multiplication and one of a division, ≤ 2 ulp, so 1e-15 relative is ample.
        for ((key, a), (_, b)) in param_leaves(&saved).iter().zip(param_leaves(&expected)) {
            match (a.as_f64(), b.as_f64()) {
                (Some(x), Some(y)) => assert!(
                    (x - y).abs() <= 1e-15 * y.abs(),
                    "{key}: saved {x}, loaded {y}"
                ),
                _ => assert_eq!(*a, b, "{key}"),
            }
        }
    }

    #[test]
    fn clicking_a_contact_event_shows_that_instant() {
        // A dynamic run on the linear stand-in at 2000 rpm: its events are located after the run.
        let opts = ExploreOptions {
            mode: Some(RunMode::Dynamic),
            ..fast_options(PlotTab::ToothForces)
        };
        let mut h = harness_for(ExplorerApp::with_renderer(
            None,
            || {},
            Params::default(),
            &opts,
        ));
        step_until(&mut h, "dynamic run", |h| {
            h.state()
                .shown_run()
                .is_some_and(|r| r.request.mode == RunMode::Dynamic)
        });
        open_section(&mut h, "Contact events");
        let run = h.state().shown_run().expect("run").clone();
        let events = run.events.clone().expect("events located");
        let exits: Vec<&ContactEvent> = events
            .iter()
            .filter(|e| e.kind == EventKind::Exit)
            .collect();
        assert!(!exits.is_empty(), "{events:#?}");
        // The list shows every event but the pair-count changes, each as a button of its kind.
        let listed = events
            .iter()
            .filter(|e| e.kind != EventKind::PairsInContactChanged)
            .count();
        let header = format!("{listed} events");
        assert!(
            h.query_all_by_label_contains(&header).next().is_some(),
            "list header {header:?}"
        );
        let buttons = h.query_all_by_role_and_label(Role::Button, "exit").count();
        assert_eq!(buttons, exits.len());
        // Click the last exit: playback pauses on the frame nearest its time, i.e. within half a
        // frame interval of it.
        h.query_all_by_role_and_label(Role::Button, "exit")
            .last()
            .expect("an exit button")
            .click_accesskit();
        h.run_steps(3);
        let t = exits.last().and_then(|e| e.time).expect("a timed event");
        let interval = (run.frames[1].time - run.frames[0].time).abs();
        let shown = h.state().shown_frame().expect("a frame").time;
        assert!(
            (shown - t).abs() <= 0.5 * interval * (1.0 + 1e-9),
            "shown {shown} s for an exit at {t} s (frames {interval} s apart)"
        );
        assert!(
            h.query_by_role_and_label(Role::Button, "Play").is_some(),
            "playback paused"
        );
    }

    #[test]
    fn the_flank_modification_drawing_is_offered_for_a_modified_pair_only() {
        let preset =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/presets/paper_tip_relief.toml");
        let relieved = gearscope::config::load(&preset).expect("the tip-relief preset");
        for (params, offered) in [(relieved, true), (Params::default(), false)] {
            let mut h = harness_for(ExplorerApp::with_renderer(
                None,
                || {},
                params,
                &fast_options(PlotTab::ToothForces),
            ));
            wait_for_kinematic_run(&mut h);
            h.run_steps(2);
            assert_eq!(
                h.query_by_label("flank modification ×").is_some(),
                offered,
                "tip relief {}",
                params.pinion.modification.tip_relief.amount
            );
        }
    }

    #[test]
    fn the_frame_slider_counts_frames_as_the_readout_does() {
        // The readout says "frame i/n" with i counted from 1; the slider shows the same i.
        let mut h = explorer(PlotTab::ToothForces);
        wait_for_kinematic_run(&mut h);
        for _ in 0..3 {
            press(&mut h, "step >");
        }
        let run = h.state().shown_run().expect("run");
        let shown = h.state().shown_frame().expect("frame");
        let index = run
            .frames
            .iter()
            .position(|f| std::ptr::eq(f, shown))
            .expect("the shown frame is one of the run's");
        let sliders: Vec<(String, Option<f64>)> = h
            .query_all_by_role(Role::Slider)
            .map(|n| {
                (
                    n.accesskit_node().label().unwrap_or_default(),
                    n.accesskit_node().numeric_value(),
                )
            })
            .collect();
        let frame_slider = sliders
            .iter()
            .find(|(label, _)| label.contains("frame"))
            .unwrap_or_else(|| panic!("no frame slider among {sliders:?}"));
        assert_eq!(frame_slider.1, Some((index + 1) as f64), "{sliders:?}");
        let n = run.frames.len();
        assert!((1..=n).contains(&(index + 1)));
    }

    #[test]
    fn labels_of_close_critical_speeds_do_not_overlap() {
        // Three critical speeds 30 rpm apart (a few pixels at this plot's scale): their labels
        // would lie on top of each other in one row.
        use gearscope::analysis::modes::CriticalSpeed;
        let mut h = explorer(PlotTab::Sweep);
        let at = |name, rpm: f64| CriticalSpeed {
            name,
            rad_s: rpm * std::f64::consts::TAU / 60.0,
        };
        h.state_mut().handle_worker_event(WorkerEvent::SweepDone {
            rows: resonant_sweep(3150.0),
            cancelled: false,
            critical_speeds: vec![
                at("ω_n,1", 3000.0),
                at("ω_p,f", 3030.0),
                at("ω_g,f", 3060.0),
            ],
        });
        h.run_steps(3);
        let rects = h.state().sweep_panel().label_rects().to_vec();
        assert_eq!(rects.len(), 3, "{rects:?}");
        let centres: Vec<f32> = rects.iter().map(|r| r.center().x).collect();
        assert!(
            centres
                .windows(2)
                .all(|w| (w[1] - w[0]).abs() < 0.5 * rects[0].width()),
            "the test's speeds must be closer than a label's width: {rects:?}"
        );
        for i in 0..3 {
            for j in i + 1..3 {
                assert!(
                    !rects[i].intersects(rects[j]),
                    "labels {i} and {j} overlap: {:?} {:?}",
                    rects[i],
                    rects[j]
                );
            }
        }
    }

    /// Every text drawn in the last frame, with its rectangle [pt].
    fn drawn_texts(h: &Harness<'_, ExplorerApp>) -> Vec<(String, egui::Rect)> {
        fn walk(shape: &egui::Shape, out: &mut Vec<(String, egui::Rect)>) {
            match shape {
                egui::Shape::Text(t) => out.push((
                    t.galley.text().to_owned(),
                    t.galley.rect.translate(t.pos.to_vec2()),
                )),
                egui::Shape::Vec(v) => v.iter().for_each(|s| walk(s, out)),
                _ => {}
            }
        }
        let mut out = Vec::new();
        for clipped in &h.output().shapes {
            walk(&clipped.shape, &mut out);
        }
        out
    }

    /// A tick label's number (egui_plot may write a minus sign and group digits with spaces).
    fn tick_value(text: &str) -> Option<f64> {
        let plain: String = text
            .chars()
            .filter(|c| !c.is_whitespace())
            .map(|c| if c == '−' { '-' } else { c })
            .collect();
        plain.parse().ok()
    }

    /// The legend of plot `id` lies above its frame, none of the `series` names is drawn inside
    /// the frame (where egui_plot's own legend would sit), and both axes carry at least two
    /// numeric tick labels next to the frame.
    fn assert_legend_outside_and_ticks(h: &Harness<'_, ExplorerApp>, id: &str, series: &[&str]) {
        use gearscope::app::legend::{frame_mark, legend_mark};
        use gearscope::app::marks;
        let frame = marks::get(&h.ctx, &frame_mark(id)).unwrap_or_else(|| panic!("{id}: no frame"));
        let legend =
            marks::get(&h.ctx, &legend_mark(id)).unwrap_or_else(|| panic!("{id}: no legend"));
        assert!(
            legend.bottom() <= frame.top(),
            "{id}: the legend {legend:?} reaches into the frame {frame:?}"
        );
        let texts = drawn_texts(h);
        for name in series {
            assert!(
                texts
                    .iter()
                    .any(|(t, r)| t == name && legend.contains_rect(*r)),
                "{id}: {name:?} is not in the legend row"
            );
            assert!(
                !texts.iter().any(|(t, r)| t == name && frame.intersects(*r)),
                "{id}: {name:?} is drawn inside the plot frame"
            );
        }
        let numbers = texts
            .iter()
            .filter(|(t, _)| tick_value(t).is_some())
            .map(|(_, r)| r.center());
        // x ticks: just below the frame, within its width; y ticks: just left of it, within
        // its height (the axis titles lie farther out and are not numbers).
        let x_ticks = numbers
            .clone()
            .filter(|c| c.y > frame.bottom() && c.y < frame.bottom() + 30.0)
            .filter(|c| c.x >= frame.left() && c.x <= frame.right())
            .count();
        let y_ticks = numbers
            .filter(|c| c.x < frame.left() && c.x > frame.left() - 80.0)
            .filter(|c| c.y >= frame.top() && c.y <= frame.bottom())
            .count();
        assert!(x_ticks >= 2, "{id}: {x_ticks} tick labels on the x axis");
        assert!(y_ticks >= 2, "{id}: {y_ticks} tick labels on the y axis");
    }

    /// The explorer after its first dynamic run (linear stand-in, 1000 rpm): every plot has data.
    fn explorer_with_dynamic_run(plot: PlotTab) -> Harness<'static, ExplorerApp> {
        let opts = ExploreOptions {
            mode: Some(RunMode::Dynamic),
            ..fast_options(plot)
        };
        let mut h = harness_for(ExplorerApp::with_renderer(
            None,
            || {},
            Params::default(),
            &opts,
        ));
        step_until(&mut h, "dynamic run", |h| {
            h.state()
                .shown_run()
                .is_some_and(|r| r.request.mode == RunMode::Dynamic)
        });
        h.run_steps(3);
        h
    }

    #[test]
    fn plot_legends_sit_outside_the_frames_and_every_axis_has_ticks() {
        let mut h = explorer_with_dynamic_run(PlotTab::ToothForces);
        let pairs: Vec<String> = drawn_texts(&h)
            .into_iter()
            .map(|(t, _)| t)
            .filter(|t| {
                t.strip_prefix("pair ")
                    .is_some_and(|k| k.parse::<i32>().is_ok())
            })
            .collect();
        assert!(!pairs.is_empty(), "the tooth-force legend names the pairs");
        let pairs: Vec<&str> = pairs.iter().map(String::as_str).collect();
        assert_legend_outside_and_ticks(&h, "tooth_forces", &pairs);
        let bearing = [
            "pinion normal",
            "pinion frictional",
            "gear normal",
            "gear frictional",
        ];
        for (tab, id, series) in [
            ("Bearing forces", "bearing", &bearing[..]),
            ("Overlap δ", "overlap", &[][..]),
            ("Transmission error", "te", &["transmission error"][..]),
            ("Spectrum", "spectrum", &["mesh orders k z_p"][..]),
            ("Campbell", "campbell", &[][..]),
        ] {
            h.get_by_label(tab).click();
            h.run_steps(3);
            assert_legend_outside_and_ticks(&h, id, series);
        }
        h.get_by_label("Speed sweep").click();
        h.run_steps(2);
        h.state_mut().handle_worker_event(WorkerEvent::SweepDone {
            rows: resonant_sweep(3150.0),
            cancelled: false,
            critical_speeds: Vec::new(),
        });
        h.run_steps(3);
        assert_legend_outside_and_ticks(&h, "sweep", &bearing);
    }

    #[test]
    fn clicking_a_legend_entry_hides_and_shows_its_series() {
        use egui::accesskit::Toggled;
        let mut h = explorer(PlotTab::BearingForces);
        wait_for_kinematic_run(&mut h);
        h.run_steps(3);
        let selected = |h: &Harness<'_, ExplorerApp>| {
            h.get_by_label("gear frictional")
                .accesskit_node()
                .toggled()
                .map(|t| t == Toggled::True)
        };
        assert_eq!(selected(&h), Some(true), "shown at first");
        h.get_by_label("gear frictional").click();
        h.run_steps(3);
        assert_eq!(selected(&h), Some(false), "hidden after a click");
        h.get_by_label("gear frictional").click();
        h.run_steps(3);
        assert_eq!(selected(&h), Some(true), "shown again");
    }

    /// The README's explorer picture: the tip-relief preset at 2000 rpm (FE model), the modified
    /// flanks drawn magnified, the tooth-force plot. Run on demand (it writes
    /// `assets/explorer_tip_relief.png`, or into `GEARSCOPE_SCREENSHOT_DIR`):
    /// `cargo test --features ui-tests --test explorer_ui -- --ignored readme_picture`.
    /// It checks that the picture shows what the caption says: the flank overlay's yellow in
    /// the scene and the legend row above the plot.
    #[test]
    #[ignore = "writes the README's picture; run on demand"]
    fn readme_picture_of_the_explorer_with_the_flank_drawing() {
        use egui::accesskit::Toggled;
        if let Err(e) = gearscope::render::Headless::new() {
            panic!("the README picture needs a wgpu adapter: {e}");
        }
        let render_state = egui_kittest::wgpu::create_render_state(
            egui_kittest::wgpu::default_wgpu_setup(),
            egui_wgpu::RendererOptions::PREDICTABLE,
        );
        let preset =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/presets/paper_tip_relief.toml");
        let params = gearscope::config::load(&preset).expect("the tip-relief preset");
        let opts = ExploreOptions {
            mode: Some(RunMode::Dynamic),
            rpm: Some(2000.0),
            plot: Some(PlotTab::ToothForces),
            ..ExploreOptions::default()
        };
        let app = ExplorerApp::with_renderer(Some(&render_state), || {}, params, &opts);
        let mut h = builder()
            .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
                render_state,
            ))
            .build_ui_state(|ui, app: &mut ExplorerApp| app.show(ui), app);
        step_until(&mut h, "dynamic run", |h| {
            h.state()
                .shown_run()
                .is_some_and(|r| r.request.mode == RunMode::Dynamic)
        });
        // The flank drawing is on by default for a modified pair.
        let flank = h.get_by_role_and_label(Role::CheckBox, "flank modification ×");
        assert_eq!(flank.accesskit_node().toggled(), Some(Toggled::True));
        press(&mut h, "Mesh zone");
        h.run_steps(4);
        let image = h.render().expect("rendered");
        let scene = gearscope::app::marks::get(&h.ctx, gearscope::app::marks::SCENE)
            .expect("the scene was drawn");
        let ppp = h.ctx.pixels_per_point();
        let yellow = (scene.min.y * ppp) as u32..(scene.max.y * ppp) as u32;
        let yellowish = image
            .enumerate_pixels()
            .filter(|(x, y, _)| {
                yellow.contains(y)
                    && (scene.min.x * ppp) as u32 <= *x
                    && *x < (scene.max.x * ppp) as u32
            })
            .filter(|(_, _, p)| p[0] > 180 && p[1] > 160 && p[2] < 90)
            .count();
        let dir = std::env::var_os("GEARSCOPE_SCREENSHOT_DIR")
            .map(std::path::PathBuf::from)
            .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("assets"));
        let path = dir.join("explorer_tip_relief.png");
        let file = std::fs::File::create(&path).expect("the picture's file");
        let mut encoder = png::Encoder::new(file, image.width(), image.height());
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().expect("png header");
        writer.write_image_data(image.as_raw()).expect("png data");
        skipped_note!("wrote {}", path.display());
        assert!(yellowish > 200, "{yellowish} yellow pixels in the scene");
    }

    #[test]
    fn a_per_tooth_list_is_edited_as_a_table_and_applied() {
        let dir = tempfile::tempdir().expect("tempdir");
        let saved_path = dir.path().join("saved.toml");
        let mut h = explorer(PlotTab::ToothForces);
        open_section(&mut h, "Parameters");
        open_section(&mut h, "Pinion");
        // The "table" button on the row of the pinion's pitch deviations (the nearest one below
        // or beside that row's label).
        let row = h.get_by_label("pitch deviations f_pt,k").rect();
        let at = h
            .get_all_by_role_and_label(Role::Button, "table")
            .map(|b| b.rect())
            .min_by(|a, b| {
                (a.center().y - row.center().y)
                    .abs()
                    .total_cmp(&(b.center().y - row.center().y).abs())
            })
            .expect("a table button");
        h.get_all_by_role_and_label(Role::Button, "table")
            .find(|b| b.rect() == at)
            .expect("the button")
            .click_accesskit();
        h.run_steps(3);
        assert!(shows(
            &h,
            "pinion.modification.pitch_deviations_um: one value per tooth, 20 teeth"
        ));
        press(&mut h, "20 values");
        assert!(h.query_by_label("tooth 19").is_some(), "a row per tooth");
        assert!(
            h.query_by_label("tooth 20").is_none(),
            "no row past the last tooth"
        );
        field(&h, "tooth 3").set_value_accesskit(10.0);
        h.run_steps(3);
        assert!(is_enabled(&button(&h, "Apply")), "a valid list applies");
        press(&mut h, "Apply");
        set_toml_path(&mut h, &saved_path);
        press(&mut h, "Save");
        let saved = gearscope::config::load(&saved_path).expect("the saved file loads");
        let list = saved.pinion.modification.pitch_deviations.as_slice();
        assert_eq!(list.len(), 20);
        // 10 µm through the key's unit: one multiplication by 1e-6.
        assert!((list[3] - 10e-6).abs() < 1e-20, "{list:?}");
        assert!(list.iter().enumerate().all(|(k, &v)| k == 3 || v == 0.0));
        // An out-of-range value (the key allows ±1000 µm) is marked and not applied.
        field(&h, "tooth 5").set_value_accesskit(5000.0);
        h.run_steps(3);
        assert!(
            !is_enabled(&button(&h, "Apply")),
            "an invalid list is never applied"
        );
    }

    #[test]
    fn a_profile_csv_chosen_in_the_file_dialog_is_read_and_applied() {
        const KEY: &str = "gear.modification.profile_deviation_csv";
        let dir = tempfile::tempdir().expect("tempdir");
        let good = dir.path().join("measured.csv");
        std::fs::write(&good, "roll_length_mm,deviation_um\n5,0\n15,1.5\n28,3\n").expect("csv");
        let bad = dir.path().join("not_monotone.csv");
        std::fs::write(&bad, "roll_length_mm,deviation_um\n5,0\n4,1\n").expect("csv");
        let saved_path = dir.path().join("saved.toml");
        let mut h = explorer(PlotTab::ToothForces);
        open_section(&mut h, "Parameters");
        open_section(&mut h, "Gear");
        assert!(
            h.get_all_by_role_and_label(Role::Button, "browse").count() == 1,
            "the open gear section's profile CSV row has a browse button"
        );
        // ... inside the panel, and the row does not widen the panel: the panel grows to its
        // widest row (330 px asked), and the CSV row's default-width field once made it 588 px
        // wide with the button past the browser's visible panel; now the widest rows give 394.
        let panel = gearscope::app::marks::get(&h.ctx, gearscope::app::marks::CONTROLS_PANEL)
            .expect("the controls panel");
        let browse = gearscope::app::marks::get(&h.ctx, &gearscope::app::marks::browse(KEY))
            .expect("the browse button");
        assert!(
            browse.max.x <= panel.max.x && browse.min.x >= panel.min.x,
            "browse button {browse:?} outside the controls panel {panel:?}"
        );
        assert!(
            panel.width() < 420.0,
            "the controls panel grew to {} px",
            panel.width()
        );
        // ... and stays as it is (a row as wide as the room it is given grows the panel by a
        // few px in every frame).
        h.run_steps(30);
        let later = gearscope::app::marks::get(&h.ctx, gearscope::app::marks::CONTROLS_PANEL)
            .expect("the controls panel");
        assert_eq!(
            panel.width(),
            later.width(),
            "the controls panel keeps growing"
        );
        // The dialog's answer (the desktop's dialog cannot be driven from a test): a file that
        // does not read is marked on its key and never applied ...
        h.state_mut().params_panel_mut().file_chosen(KEY, &bad);
        h.run_steps(3);
        assert!(
            !is_enabled(&button(&h, "Apply")),
            "a bad CSV is never applied"
        );
        assert!(shows(&h, KEY), "the problem names the key");
        // ... a good one is read as if typed, applied and saved.
        h.state_mut().params_panel_mut().file_chosen(KEY, &good);
        h.run_steps(3);
        assert!(is_enabled(&button(&h, "Apply")));
        press(&mut h, "Apply");
        set_toml_path(&mut h, &saved_path);
        press(&mut h, "Save");
        let saved = gearscope::config::load(&saved_path).expect("the saved file loads");
        let profile = &saved.gear.modification.measured_profile;
        assert_eq!(profile.path(), good.display().to_string());
        let (roll, deviation) = profile.samples();
        assert_eq!(roll.len(), 3);
        // 15 mm and 1.5 µm through the keys' units.
        assert!((roll[1] - 15e-3).abs() < 1e-18 && (deviation[1] - 1.5e-6).abs() < 1e-21);
    }

    #[test]
    fn the_export_buttons_write_the_files() {
        let mut h = explorer(PlotTab::ToothForces);
        wait_for_kinematic_run(&mut h);
        open_section(&mut h, "Export");
        let dir = tempfile::tempdir().expect("tempdir");
        let csv = dir.path().join("run.csv");
        h.get_by_label("file")
            .set_text_value_accesskit(&csv.display().to_string());
        h.run_steps(2);

        press(&mut h, "Export traces (CSV)");
        let text = std::fs::read_to_string(&csv).expect("the CSV was written");
        let lines: Vec<&str> = text.lines().collect();
        // A header and one row per frame: the kinematic mode shows two mesh cycles of 120.
        assert_eq!(lines.len(), 1 + 240);
        let columns = lines[0].split(',').count();
        assert_eq!(columns, 8 + 3 * 5);
        assert!(lines.iter().all(|l| l.split(',').count() == columns));
        assert!(h.query_by_label_contains("wrote").is_some());

        #[cfg(feature = "rerun")]
        {
            use rerun::external::re_log_encoding::DecoderApp;
            use rerun::log::LogMsg;
            press(&mut h, "Export run (Rerun .rrd)");
            let rrd = dir.path().join("run.rrd");
            let file = std::fs::File::open(&rrd).expect("the recording was written");
            let mut chunks = 0;
            for msg in DecoderApp::decode_eager(std::io::BufReader::new(file)).expect("rrd header")
            {
                if let LogMsg::ArrowMsg(store, _) = msg.expect("decodable message") {
                    chunks += usize::from(store.is_recording());
                }
            }
            assert!(chunks > 0, "the recording holds data");
        }
    }

    /// The window drawn through wgpu: the screenshot button saves it, and the scene shows the
    /// gear bodies in their palette colours (the fallback without wgpu has neither).
    #[test]
    fn the_screenshot_button_saves_the_drawn_scene() {
        if let Err(e) = gearscope::render::Headless::new() {
            if std::env::var("GEARSCOPE_REQUIRE_GPU_TESTS").as_deref() == Ok("1") {
                panic!("explorer UI test: {e} (GEARSCOPE_REQUIRE_GPU_TESTS=1)");
            }
            skipped_note!(
                "SKIPPED explorer UI test the_screenshot_button_saves_the_drawn_scene: {e}"
            );
            return;
        }
        let render_state = egui_kittest::wgpu::create_render_state(
            egui_kittest::wgpu::default_wgpu_setup(),
            egui_wgpu::RendererOptions::PREDICTABLE,
        );
        let app = ExplorerApp::with_renderer(
            Some(&render_state),
            || {},
            Params::default(),
            &fast_options(PlotTab::ToothForces),
        );
        let mut h = builder()
            .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
                render_state,
            ))
            .build_ui_state(|ui, app: &mut ExplorerApp| app.show(ui), app);
        wait_for_kinematic_run(&mut h);
        open_section(&mut h, "Export");
        let dir = tempfile::tempdir().expect("tempdir");
        h.get_by_label("file")
            .set_text_value_accesskit(&dir.path().join("shot.csv").display().to_string());
        h.run_steps(2);
        press(&mut h, "Screenshot (PNG)");

        let png = dir.path().join("shot.png");
        let decoder = png::Decoder::new(std::io::BufReader::new(
            std::fs::File::open(&png).expect("the screenshot was written"),
        ));
        let mut reader = decoder.read_info().expect("png header");
        let mut buf = vec![0; reader.output_buffer_size().expect("size")];
        let info = reader.next_frame(&mut buf).expect("png data");
        assert_eq!(info.color_type, png::ColorType::Rgba);
        let pixels = &buf[..info.buffer_size()];
        let palette = gearscope::render::RenderOptions::default().palette;
        let count = |c: [f32; 4]| {
            pixels
                .chunks_exact(4)
                .filter(|p| {
                    (0..3).all(|i| (i32::from(p[i]) - (c[i] * 255.0).round() as i32).abs() <= 3)
                })
                .count()
        };
        let total = pixels.len() / 4;
        // The pinion and gear bodies each cover several per cent of the window in the whole-pair
        // view; 0.5 % is far above stray plot pixels of a similar colour.
        for (name, c) in [("pinion", palette.pinion_fill), ("gear", palette.gear_fill)] {
            let n = count(c);
            assert!(n * 200 > total, "{name} body: {n} of {total} pixels");
        }
    }
}
