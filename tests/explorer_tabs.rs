//! UI tests of the explorer's analysis tabs (issue 14) through `egui_kittest`: *Spectrum*,
//! *Waterfall*, *Campbell* and *Dynamic factor*.
//!
//! The app runs its real solver thread on the linear stand-in mesh model (the finite-element
//! tables take too long for a debug test), dynamic steady state at a low speed and, where a
//! sweep is needed, a real sweep of a few speeds. Each check compares what a tab drew with a
//! value obtained independently of the tab:
//! - the largest bar of the transmission error's spectrum at 300 rpm lies at the mesh order
//!   z_p (and at the mesh frequency z_p n/60 in Hz): the tooth mesh drives the TE;
//! - the Campbell tab's marked crossings are `analysis::campbell`'s of `modes` with the run's
//!   mean mesh stiffness, and its first-harmonic crossings the worker's critical speeds;
//! - K_v,sim is each converged sweep row's largest tooth force over the static one computed
//!   here, and ≥ 1 (the dynamic load adds to the static one);
//! - the waterfall's column at 1000 rpm holds the spectrum of a separate live run at 1000 rpm,
//!   and its hover readout gives f = order · n/60;
//! - a click on a speed plot sets the live run's speed to the speed under the cursor, within
//!   half the sweep's step.
//!
//! These tests draw nothing and need no graphics adapter.
#![cfg_attr(not(feature = "ui-tests"), allow(unused))]

#[cfg(not(feature = "ui-tests"))]
#[test]
fn explorer_tab_tests_are_skipped_without_the_ui_tests_feature() {
    use std::io::Write as _;
    let _ = writeln!(
        std::io::stderr(),
        "SKIPPED explorer tab tests (tests/explorer_tabs.rs): build with `--features ui-tests`"
    );
    assert_ne!(
        std::env::var("GEARSCOPE_REQUIRE_GPU_TESTS").as_deref(),
        Ok("1"),
        "the explorer tab tests are mandatory here: run with --features ui-tests"
    );
}

#[cfg(feature = "ui-tests")]
mod ui {
    use eframe::egui;
    use egui::accesskit::Role;
    use egui_kittest::kittest::{NodeT, Queryable};
    use egui_kittest::Harness;
    use gearscope::analysis::campbell::campbell;
    use gearscope::analysis::dynamic_factor::static_max_tooth_force;
    use gearscope::analysis::mesh_model::MeshModelChoice;
    use gearscope::analysis::modes::modes;
    use gearscope::app::explorer::{ExploreOptions, ExplorerApp};
    use gearscope::app::plot_tabs::PlotTab;
    use gearscope::app::worker::{ModelChoice, RunMode};
    use gearscope::compliance::ComplianceSettings;
    use gearscope::Params;
    use std::time::{Duration, Instant};

    /// Longest wait for the solver thread (a debug build on a shared two-core machine).
    const SOLVER_TIMEOUT: Duration = Duration::from_secs(600);

    /// Pair stiffness of the linear stand-in [N/m] (as tests/explorer_ui.rs).
    const PAIR_STIFFNESS: f64 = 2e8;

    fn model() -> ModelChoice {
        ModelChoice::Linear {
            pair_stiffness: PAIR_STIFFNESS,
        }
    }

    /// A dynamic steady state at `rpm` on the linear stand-in, optionally with a sweep.
    fn options(rpm: f64, plot: PlotTab, sweep: Option<[f64; 3]>) -> ExploreOptions {
        ExploreOptions {
            mode: Some(RunMode::Dynamic),
            model: Some(model()),
            rpm: Some(rpm),
            plot: Some(plot),
            sweep,
            ..ExploreOptions::default()
        }
    }

    fn explorer(opts: &ExploreOptions) -> Harness<'static, ExplorerApp> {
        let app = ExplorerApp::with_renderer(None, || {}, Params::default(), opts);
        Harness::builder()
            .with_size(egui::vec2(1280.0, 800.0))
            .build_ui_state(|ui, app: &mut ExplorerApp| app.show(ui), app)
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

    /// Waits for the first run's spectra (they come right after its frames).
    fn wait_for_spectra(h: &mut Harness<'_, ExplorerApp>) {
        step_until(h, "spectra of the run", |h| {
            h.state()
                .analysis_tabs()
                .spectrum
                .shown_spectrum()
                .is_some()
        });
    }

    /// Selects a plot tab by its button.
    fn select_tab(h: &mut Harness<'_, ExplorerApp>, name: &str) {
        h.get_by_role_and_label(Role::Button, name).click();
        h.run_steps(3);
    }

    /// A click: press and release at `at` without moving.
    fn click_at(h: &mut Harness<'_, ExplorerApp>, at: egui::Pos2) {
        h.hover_at(at);
        h.step();
        h.drag_at(at);
        h.step();
        h.drop_at(at);
        h.run_steps(3);
    }

    /// The run panel's speed [rpm].
    fn speed_field(h: &Harness<'_, ExplorerApp>) -> f64 {
        h.get_by_label("speed [rpm]")
            .accesskit_node()
            .numeric_value()
            .expect("the speed field has a value")
    }

    /// Whether some widget shows `text` (in its name or its value: a label's text is its value).
    fn shows(h: &Harness<'_, ExplorerApp>, text: &str) -> bool {
        h.query_all_by(|n| {
            n.label().is_some_and(|l| l.contains(text))
                || n.value().is_some_and(|v| v.contains(text))
        })
        .next()
        .is_some()
    }

    #[test]
    fn each_analysis_tab_draws_its_heading() {
        let mut h = explorer(&options(300.0, PlotTab::ToothForces, None));
        wait_for_spectra(&mut h);
        for (tab, heading) in [
            ("Spectrum", "Spectrum of the transmission error at 300 rpm"),
            ("Campbell", "Campbell diagram: natural frequencies"),
            ("Dynamic factor", "Dynamic factor: run a speed sweep"),
            ("Waterfall", "Waterfall"),
        ] {
            select_tab(&mut h, tab);
            assert!(shows(&h, heading), "the {tab} tab shows {heading:?}");
        }
    }

    #[test]
    fn the_largest_transmission_error_bar_at_low_speed_is_at_the_mesh_order() {
        let mut h = explorer(&options(300.0, PlotTab::Spectrum, None));
        wait_for_spectra(&mut h);
        h.run_steps(2);
        let z_p = f64::from(Params::default().pinion.teeth);
        let spectrum = h
            .state()
            .analysis_tabs()
            .spectrum
            .shown_spectrum()
            .expect("spectrum")
            .clone();
        // A half bin in orders: the bars are one bin apart.
        let half_bin = 0.5 * spectrum.resolution_hz() / spectrum.rotation_hz;
        let largest = |h: &Harness<'_, ExplorerApp>| {
            let bars = h.state().analysis_tabs().spectrum.drawn_bars().to_vec();
            assert!(bars.len() > 10, "{} bars drawn", bars.len());
            bars.into_iter()
                .max_by(|a, b| a[1].total_cmp(&b[1]))
                .expect("bars")
        };
        let [order, amplitude] = largest(&h);
        assert!(
            (order - z_p).abs() < half_bin,
            "largest TE bar at order {order}, the mesh order is {z_p}"
        );
        assert!(amplitude > 0.0 && amplitude.is_finite());
        // In Hz: the mesh frequency z_p n/60 = 100 Hz at 300 rpm.
        h.get_by_role_and_label(Role::Button, "Hz").click();
        h.run_steps(3);
        let [hz, _] = largest(&h);
        let mesh_hz = z_p * 300.0 / 60.0;
        assert!(
            (hz - mesh_hz).abs() < half_bin * spectrum.rotation_hz,
            "largest TE bar at {hz} Hz, the mesh frequency is {mesh_hz} Hz"
        );
        assert!(
            shows(&h, "whole periods, no window"),
            "the window is stated"
        );
    }

    #[test]
    fn the_campbell_tab_marks_the_crossings_of_campbell_and_a_click_jumps_there() {
        let mut h = explorer(&options(300.0, PlotTab::Campbell, None));
        wait_for_spectra(&mut h);
        h.run_steps(2);
        let params = Params::default();
        // Independently: the mean mesh stiffness of the run's loaded frames, its modes, the
        // diagram over the tab's range (0 to the sweep panel's 7000 rpm, which holds 1.1 × 300).
        let run = h.state().shown_run().expect("run");
        let loaded: Vec<f64> = run
            .frames
            .iter()
            .map(|f| f.mesh_stiffness)
            .filter(|k| *k > 0.0)
            .collect();
        let k = loaded.iter().sum::<f64>() / loaded.len() as f64;
        let expected = campbell(&modes(&params, k).expect("modes"), 0.0, 7000.0, 5).expect("cb");
        let drawn = h
            .state()
            .analysis_tabs()
            .campbell
            .diagram()
            .expect("the Campbell diagram was drawn")
            .clone();
        assert!(!expected.crossings.is_empty());
        assert_eq!(drawn.crossings.len(), expected.crossings.len());
        for (d, e) in drawn.crossings.iter().zip(&expected.crossings) {
            // The same closed form of the same stiffness: equal to round-off.
            assert_eq!((d.name, d.harmonic), (e.name, e.harmonic));
            assert!((d.rpm - e.rpm).abs() <= 1e-9 * e.rpm, "{d:?} vs {e:?}");
        }
        // The first-harmonic crossings are the critical speeds the worker computed for the run.
        for c in &run.critical_speeds {
            if c.rpm() <= 7000.0 {
                let x = drawn
                    .crossings
                    .iter()
                    .find(|x| x.name == c.name && x.harmonic == 1)
                    .unwrap_or_else(|| panic!("no crossing of {}", c.name));
                assert!((x.rpm - c.rpm()).abs() <= 1e-9 * c.rpm());
            }
        }
        // A click at 4321 rpm (1000 Hz, inside the plot) picks that speed, rounded to 10 rpm.
        let at = h
            .state()
            .analysis_tabs()
            .campbell
            .screen_position(4321.0, 1000.0)
            .expect("plot drawn");
        click_at(&mut h, at);
        let half_step = 0.5 * h.state().sweep_panel().step_rpm;
        let speed = speed_field(&h);
        assert!(
            (speed - 4321.0).abs() <= half_step,
            "clicked 4321 rpm, the run asks for {speed} rpm"
        );
    }

    /// Runs a real sweep 1000–3000 rpm, step 500, and waits for its analysis.
    fn swept() -> Harness<'static, ExplorerApp> {
        let mut h = explorer(&options(
            1000.0,
            PlotTab::Sweep,
            Some([1000.0, 3000.0, 500.0]),
        ));
        step_until(&mut h, "sweep analysis", |h| {
            h.state()
                .analysis_tabs()
                .dynamic_factor
                .static_force_n()
                .is_some()
        });
        h
    }

    #[test]
    fn the_dynamic_factor_tab_shows_kv_sim_of_the_sweep_and_a_click_jumps_there() {
        let mut h = swept();
        select_tab(&mut h, "Dynamic factor");
        let params = Params::default();
        let linear = MeshModelChoice::Linear {
            pair_stiffness: PAIR_STIFFNESS,
        }
        .build(&params, &ComplianceSettings::default(), "pair stiffness")
        .expect("model");
        let f_static = static_max_tooth_force(linear.as_ref(), &params, false).expect("static");
        let tabs = h.state().analysis_tabs();
        assert_eq!(tabs.dynamic_factor.static_force_n(), Some(f_static));
        let rows = h.state().sweep_panel().rows.clone();
        assert_eq!(rows.len(), 5);
        let kv = tabs.dynamic_factor.kv_sim();
        let converged: Vec<_> = rows.iter().filter(|r| r.converged).collect();
        assert_eq!(kv.len(), converged.len());
        for ([rpm, k], r) in kv.iter().zip(&converged) {
            assert_eq!(*rpm, r.rpm);
            assert!((k - r.max_tooth_force_n / f_static).abs() <= 1e-12 * k);
            assert!(*k >= 1.0, "K_v,sim = {k} at {rpm} rpm");
        }
        eprintln!("K_v,sim of the sweep (rpm, K_v): {kv:?}; static tooth force {f_static:.1} N");
        assert!(shows(&h, "Dynamic factor: K_v,sim = largest dynamic"));
        // A click at 2240 rpm on the K_v level of the curve picks that speed.
        let y = kv.iter().map(|p| p[1]).sum::<f64>() / kv.len() as f64;
        let at = h
            .state()
            .analysis_tabs()
            .dynamic_factor
            .screen_position(2240.0, y)
            .expect("plot drawn");
        click_at(&mut h, at);
        let speed = speed_field(&h);
        assert!(
            (speed - 2240.0).abs() <= 250.0,
            "clicked 2240 rpm, the run asks for {speed} rpm (step 500 rpm)"
        );
    }

    #[test]
    fn the_waterfall_holds_the_live_runs_spectrum_reads_out_a_cell_and_a_click_jumps_there() {
        let mut h = swept();
        // The live run (1000 rpm, run before the sweep) has its own spectra.
        wait_for_spectra(&mut h);
        select_tab(&mut h, "Waterfall");
        let z_p = f64::from(Params::default().pinion.teeth);
        let tabs = h.state().analysis_tabs();
        let grid = tabs
            .waterfall
            .grid()
            .expect("the waterfall was drawn")
            .clone();
        assert_eq!(grid.columns, 5, "1000 … 3000 rpm in steps of 500");
        assert_eq!(grid.step_rpm, 500.0);
        // The sweep's column at 1000 rpm is the spectrum of its first speed's run, which starts
        // as the live run at 1000 rpm does (from the static equilibrium) and is settled by the
        // same criterion over 5 windows instead of 3 (`SWEEP_SETTLE_WINDOWS`): equal to what
        // that criterion leaves, its 0.5 % (measured: 0.07 % at the mesh order; the mesh-order
        // line of the next speed, 1500 rpm, differs by far more).
        let live = tabs.spectrum.shown_spectrum().expect("live spectrum");
        let live_amplitude = live.at_order(z_p).expect("mesh order line").amplitude;
        let cell = grid.cell(1000.0, z_p).expect("cell");
        assert_eq!((cell.rpm, cell.order), (1000.0, z_p));
        let a = cell.amplitude.expect("data");
        assert!(
            (a - live_amplitude).abs() <= 5e-3 * live_amplitude,
            "waterfall {a} m vs live run {live_amplitude} m"
        );
        let next = grid
            .cell(1500.0, z_p)
            .and_then(|c| c.amplitude)
            .expect("data");
        assert!(
            (next - live_amplitude).abs() > 5e-3 * live_amplitude,
            "the 1500 rpm column ({next} m) would pass for 1000 rpm ({live_amplitude} m)"
        );
        // Hovering over (2000 rpm, order z_p) reads out f = z_p · 2000/60 Hz.
        let at = tabs
            .waterfall
            .screen_position(2000.0, z_p)
            .expect("plot drawn");
        h.hover_at(at);
        h.run_steps(2);
        let hovered = h
            .state()
            .analysis_tabs()
            .waterfall
            .hovered()
            .expect("a cell under the cursor");
        assert_eq!((hovered.rpm, hovered.order), (2000.0, z_p));
        let hz = z_p * 2000.0 / 60.0;
        assert!((hovered.frequency_hz - hz).abs() < 1e-9 * hz);
        assert!(
            shows(&h, &format!("f = {hz:.1} Hz")),
            "the readout shows {hz:.1} Hz"
        );
        // A click at 2240 rpm picks that speed.
        let at = h
            .state()
            .analysis_tabs()
            .waterfall
            .screen_position(2240.0, z_p)
            .expect("plot drawn");
        click_at(&mut h, at);
        let speed = speed_field(&h);
        assert!(
            (speed - 2240.0).abs() <= 250.0,
            "clicked 2240 rpm, the run asks for {speed} rpm (step 500 rpm)"
        );
    }

    /// The waterfall drawn through wgpu (a software adapter such as lavapipe is enough): at the
    /// centre of each speed's mesh-order cell the window shows that cell's colour, so the
    /// texture is drawn and placed on its speeds and orders. Without an adapter it prints
    /// `SKIPPED …` and passes, unless `GEARSCOPE_REQUIRE_GPU_TESTS=1` (CI).
    #[test]
    fn the_waterfall_texture_shows_each_cells_colour_where_its_speed_and_order_are() {
        use gearscope::app::analysis_tabs::waterfall::colour;
        if let Err(e) = gearscope::render::Headless::new() {
            if std::env::var("GEARSCOPE_REQUIRE_GPU_TESTS").as_deref() == Ok("1") {
                panic!("explorer tab test: {e} (GEARSCOPE_REQUIRE_GPU_TESTS=1)");
            }
            // Past the harness's capture of a passing test's output, so that `cargo test` shows it.
            let _ = std::io::Write::write_fmt(
                &mut std::io::stderr(),
                format_args!("SKIPPED explorer tab test the_waterfall_texture_…: {e}\n"),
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
            &options(1000.0, PlotTab::Waterfall, Some([1000.0, 3000.0, 500.0])),
        );
        let mut h = Harness::builder()
            .with_size(egui::vec2(1280.0, 800.0))
            .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
                render_state,
            ))
            .build_ui_state(|ui, app: &mut ExplorerApp| app.show(ui), app);
        step_until(&mut h, "the sweep's spectra", |h| {
            h.state().analysis_tabs().waterfall.has_data()
        });
        select_tab(&mut h, "Waterfall");
        // Away from the map, so that no hover line covers a cell.
        h.hover_at(egui::pos2(5.0, 5.0));
        h.run_steps(3);
        let z_p = f64::from(Params::default().pinion.teeth);
        let grid = h
            .state()
            .analysis_tabs()
            .waterfall
            .grid()
            .expect("grid")
            .clone();
        let image = h.render().expect("rendered");
        let ppp = h.ctx.pixels_per_point();
        for c in 0..grid.columns {
            let rpm = grid.rpm0 + c as f64 * grid.step_rpm;
            let cell = grid.cell(rpm, z_p).expect("cell");
            let want = colour(cell.amplitude.unwrap_or(f64::NAN), grid.largest);
            // A quarter cell off the centre: the live run's line and the mesh-order lines run
            // through the centres.
            let at = h
                .state()
                .analysis_tabs()
                .waterfall
                .screen_position(rpm + 0.25 * grid.step_rpm, z_p + 0.25 * grid.bin_order)
                .expect("plot drawn");
            let (x, y) = ((at.x * ppp) as u32, (at.y * ppp) as u32);
            let got = image.get_pixel(x, y).0;
            // Texture sampling and sRGB blending round by at most a few levels.
            let close = (0..3).all(|i| (i32::from(got[i]) - i32::from(want[i])).abs() <= 4);
            assert!(
                close,
                "{rpm} rpm, order {z_p}: pixel {got:?} at ({x}, {y}), the cell's colour {want:?}"
            );
        }
    }
}
