//! `prism render` and `prism plan` as a shell user drives them: `-t`, scenes on standard input
//! (`-`, `--format`, sniffing, files relative to the current directory), images on standard
//! output (`-o -`, `--format-out`), `-D` in both commands (a repeated name is an error),
//! clap's suggestions inside prism's one-line error, help texts, and the progress bar.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

#[path = "common/cli.rs"]
mod cli;
use cli::prism;

fn tmpdir(name: &str) -> PathBuf {
    cli::scratch("cli-io", name)
}

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/mitsuba")
}

const GOOD: &str = r#"
[camera]
position = [0, 0, 5]
look_at = [0, 0, 0]
resolution = [24, 16]

[[lights]]
type = "point"
position = [2, 2, 3]
luminous_scale = 20

[materials.m]
model = "lambert"
albedo = "refl.csv"

[[objects]]
shape = "sphere"
radius = 1
material = "m"
"#;

const REFL: &str = "wavelength_nm,refl\n360,0.2\n830,0.8\n";

/// Run with `stdin` piped in, from `cwd`.
fn piped(cmd: &mut Command, cwd: &Path, stdin: &[u8]) -> Output {
    let mut c = cmd
        .current_dir(cwd)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    c.stdin.take().unwrap().write_all(stdin).unwrap();
    c.wait_with_output().unwrap()
}

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

/// Exit 2 with exactly one `error:` line containing `want`.
fn assert_usage_error(o: &Output, want: &str) {
    let e = err(o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(e.starts_with("error: ") && e.contains(want), "want {want:?} in {e}");
}

fn pixels(p: &Path) -> Vec<[f32; 3]> {
    prism::output::read::read_linear(p).unwrap().rgb
}

#[test]
fn short_t_is_threads_and_the_image_does_not_depend_on_it() {
    let d = tmpdir("threads");
    std::fs::write(d.join("s.toml"), GOOD).unwrap();
    std::fs::write(d.join("refl.csv"), REFL).unwrap();
    for (out, flag) in [("a.exr", "-t"), ("b.exr", "--threads")] {
        let n = if flag == "-t" { "1" } else { "2" };
        let o = prism()
            .current_dir(&d)
            .args(["render", "s.toml", "-o", out, "--quiet", flag, n])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", err(&o));
    }
    assert_eq!(pixels(&d.join("a.exr")), pixels(&d.join("b.exr")));
    let o = prism().current_dir(&d).args(["render", "s.toml", "-o", "c.exr", "-t", "0"]).output().unwrap();
    assert_usage_error(&o, "--threads must be at least 1");
}

#[test]
fn a_toml_scene_on_stdin_reads_its_files_relative_to_the_current_directory() {
    let d = tmpdir("stdin-toml");
    std::fs::write(d.join("s.toml"), GOOD).unwrap();
    std::fs::write(d.join("refl.csv"), REFL).unwrap();
    let o = prism().current_dir(&d).args(["render", "s.toml", "-o", "file.exr", "--quiet"]).output().unwrap();
    assert!(o.status.success(), "{}", err(&o));
    let o = piped(prism().args(["render", "-", "-o", "stdin.exr", "--quiet"]), &d, GOOD.as_bytes());
    assert!(o.status.success(), "{}", err(&o));
    assert_eq!(pixels(&d.join("file.exr")), pixels(&d.join("stdin.exr")));
    let meta = prism::output::exr_out::read(&d.join("stdin.exr")).unwrap().metadata;
    assert!(meta.iter().any(|(k, v)| k == "prism:scene" && v == "<stdin>"), "{meta:?}");
    // from another directory, refl.csv is not found, and the error says where it looked from
    let elsewhere = tmpdir("stdin-toml-elsewhere");
    let o = piped(prism().args(["render", "-", "-o", "x.exr"]), &elsewhere, GOOD.as_bytes());
    assert_usage_error(&o, "refl.csv");
    assert!(err(&o).contains("<stdin>"), "{}", err(&o));
    assert!(!elsewhere.join("x.exr").exists());
    // --format toml on an XML text: a TOML error located in <stdin>
    let o = piped(
        prism().args(["render", "-", "--format", "toml", "-o", "x.exr"]),
        &d,
        b"<scene version=\"3.0.0\"/>",
    );
    assert_usage_error(&o, "<stdin>:1:");
    // --format with a file is refused (its extension names the format)
    let o = prism()
        .current_dir(&d)
        .args(["render", "s.toml", "--format", "xml", "-o", "x.exr"])
        .output()
        .unwrap();
    assert_usage_error(&o, "--format applies to a scene read from standard input");
}

#[test]
fn a_mitsuba_scene_on_stdin_is_sniffed_and_its_includes_are_relative_to_the_cwd() {
    let d = tmpdir("stdin-xml");
    let xml = std::fs::read(fixtures().join("gaussian_include.xml")).unwrap();
    let file = d.join("file.exr");
    let o = prism()
        .arg("render")
        .arg(fixtures().join("gaussian_include.xml"))
        .arg("-o")
        .arg(&file)
        .args(["--quiet", "--spp", "2"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", err(&o));
    for format in [None, Some("xml")] {
        let out = d.join("stdin.exr");
        let mut cmd = prism();
        cmd.args(["render", "-", "--quiet", "--spp", "2", "-o"]).arg(&out);
        if let Some(f) = format {
            cmd.args(["--format", f]);
        }
        let o = piped(&mut cmd, &fixtures(), &xml);
        assert!(o.status.success(), "{format:?}: {}", err(&o));
        assert_eq!(pixels(&file), pixels(&out), "{format:?}");
    }
    let o = piped(prism().args(["render", "-", "-o", "x.exr"]), &d, &xml);
    assert_usage_error(&o, "include_bsdfs.xml");
}

#[test]
fn images_go_to_stdout_byte_for_byte_as_to_a_file() {
    let d = tmpdir("stdout");
    std::fs::write(d.join("s.toml"), GOOD).unwrap();
    std::fs::write(d.join("refl.csv"), REFL).unwrap();
    for fmt in ["png", "exr"] {
        let name = format!("o.{fmt}");
        let o = prism().current_dir(&d).args(["render", "s.toml", "--quiet", "-o", &name]).output().unwrap();
        assert!(o.status.success(), "{}", err(&o));
        let o = prism()
            .current_dir(&d)
            .args(["render", "s.toml", "-o", "-", "--format-out", fmt])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", err(&o));
        let file = std::fs::read(d.join(&name)).unwrap();
        if fmt == "png" {
            assert!(o.stdout == file, "{fmt}: stdout and file differ");
        } else {
            // EXR attributes are written in hash-map order: compare pixels and metadata
            std::fs::write(d.join("stdout.exr"), &o.stdout).unwrap();
            let (a, b) = (
                prism::output::exr_out::read(&d.join(&name)).unwrap(),
                prism::output::exr_out::read(&d.join("stdout.exr")).unwrap(),
            );
            assert_eq!(a.rgb, b.rgb);
            let sorted = |mut m: Vec<(String, String)>| {
                m.sort();
                m
            };
            assert_eq!(sorted(a.metadata), sorted(b.metadata));
        }
        assert!(err(&o).starts_with("<stdout>: 24×16"), "{}", err(&o));
    }
    let o = prism().current_dir(&d).args(["render", "s.toml", "-o", "-"]).output().unwrap();
    assert_usage_error(&o, "needs --format-out png|exr");
    assert!(o.stdout.is_empty());
    let o = prism()
        .current_dir(&d)
        .args(["render", "s.toml", "-o", "x.png", "--format-out", "exr"])
        .output()
        .unwrap();
    assert_usage_error(&o, "--format-out applies to `-o -`");
    let o = prism()
        .current_dir(&d)
        .args(["render", "s.toml", "-o", "-", "--format-out", "jpg"])
        .output()
        .unwrap();
    assert_usage_error(&o, "invalid value 'jpg'");
    // a scene error writes nothing to stdout
    let o = piped(
        prism().args(["render", "-", "-o", "-", "--format-out", "png"]),
        &d,
        b"[camera]\nfov = \"x\"\n",
    );
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(o.stdout.is_empty());
}

#[test]
fn plan_and_render_take_the_same_defines_and_refuse_a_repeated_name() {
    let scene = fixtures().join("diffuse_shadow.xml");
    let json = |args: &[&str]| -> serde_json::Value {
        let o = prism().arg("plan").arg(&scene).arg("--json").args(args).output().unwrap();
        assert!(o.status.success(), "{}", err(&o));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    assert_eq!(json(&[]), json(&["-D", "light_y=3"]), "the light's height does not change the plan");
    let d = tmpdir("defines");
    // `prism plan SCENE ARGS` and `prism render SCENE -o OUT ARGS`
    let run = |cmd: &str, args: &[&str]| -> Output {
        let mut c = prism();
        c.arg(cmd).arg(&scene).args(args);
        if cmd == "render" {
            c.arg("-o").arg(d.join("x.exr"));
        }
        c.output().unwrap()
    };
    for cmd in ["plan", "render"] {
        // the value reaches the scene: a bad one is the scene's error, at the line that uses it
        let o = run(cmd, &["-D", "light_y=abc"]);
        assert_usage_error(&o, "diffuse_shadow.xml:31:44: could not parse `abc` as a number");
        let o = run(cmd, &["-D", "spp=4", "-D", "spp=8"]);
        assert_usage_error(&o, "-D spp=8: parameter `spp` is given twice (spp=4 and spp=8)");
        let o = run(cmd, &["-D", "novalue"]);
        assert_usage_error(&o, "-D novalue: not NAME=VALUE");
        assert!(!d.join("x.exr").exists(), "{cmd}");
    }
    let o = run("render", &["-D", "spp=1", "--width", "8", "--quiet"]);
    assert!(o.status.success(), "{}", err(&o));
}

#[test]
fn clap_suggestions_stay_in_the_one_line_error() {
    let o = prism().args(["render", "s.toml", "-o", "x.png", "--thread", "2"]).output().unwrap();
    assert_usage_error(
        &o,
        "unexpected argument '--thread' found (a similar argument exists: '--threads'; see `prism --help`)",
    );
    let o = prism().args(["fresnell"]).output().unwrap();
    assert_usage_error(&o, "unrecognized subcommand 'fresnell' (");
    let e = err(&o);
    assert!(e.contains("similar subcommand") && e.contains("'fresnel'"), "{e}");
    // missing required arguments are still listed on the one line
    let o = prism().args(["render"]).output().unwrap();
    assert_usage_error(&o, "the following required arguments were not provided: --output <OUTPUT>, <SCENE>");
}

/// Every subcommand (and sub-subcommand) listed under "Commands:" in `prism [CMD] --help`.
fn subcommands(prefix: &[&str]) -> Vec<Vec<String>> {
    let o = prism().args(prefix).arg("--help").output().unwrap();
    let help = String::from_utf8_lossy(&o.stdout).to_string();
    let Some(start) = help.find("Commands:\n") else { return vec![] };
    let mut out = Vec::new();
    for line in help[start + 10..].lines().take_while(|l| !l.trim().is_empty()) {
        let name = line.split_whitespace().next().unwrap().to_string();
        if name == "help" {
            continue;
        }
        let mut path: Vec<String> = prefix.iter().map(|s| s.to_string()).collect();
        path.push(name);
        let refs: Vec<&str> = path.iter().map(String::as_str).collect();
        out.extend(subcommands(&refs));
        out.push(path);
    }
    out
}

#[test]
fn help_texts_say_what_options_do_without_section_numbers() {
    let o = prism().args(["render", "--help"]).output().unwrap();
    let help = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(help.contains("prism TOML (.toml) or Mitsuba 3 XML (.xml)"), "{help}");
    assert!(help.contains("-t, --threads"), "{help}");
    let all = subcommands(&[]);
    assert!(all.len() >= 8, "{all:?}");
    for path in all {
        let o = prism().args(&path).arg("--help").output().unwrap();
        assert!(o.status.success(), "{path:?}");
        let help = String::from_utf8_lossy(&o.stdout).to_lowercase();
        for word in ["§", "conventions", "lecture", "course", "slide"] {
            assert!(!help.contains(word), "`prism {} --help` says {word:?}:\n{help}", path.join(" "));
        }
    }
}

#[test]
fn the_progress_bar_counts_tiles_with_samples_per_second_and_eta_on_a_terminal() {
    // `script` gives the child a pseudo-terminal, so the bar is drawn; without it, skip loudly.
    if Command::new("script").arg("--version").output().is_err() {
        eprintln!("skipped: no `script` (util-linux) to provide a terminal");
        return;
    }
    let d = tmpdir("progress");
    std::fs::write(d.join("s.toml"), GOOD.replace("[24, 16]", "[256, 64]")).unwrap();
    std::fs::write(d.join("refl.csv"), REFL).unwrap();
    let cmd = format!("{} render s.toml -o o.png --spp 16 -t 1 --tile 16", env!("CARGO_BIN_EXE_prism"));
    let o = Command::new("script").current_dir(&d).args(["-qec", &cmd, "/dev/null"]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stdout));
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(text.contains("/64 tiles, "), "{text}");
    assert!(text.contains(" samples/s, ETA "), "{text}");
    // the last count drawn before the bar is cleared is all tiles, never more
    let counts: Vec<u32> = text
        .match_indices("/64 tiles")
        .filter_map(|(i, _)| {
            text[..i].rsplit(|c: char| !c.is_ascii_digit()).next().and_then(|n| n.parse().ok())
        })
        .collect();
    assert!(!counts.is_empty() && counts.iter().all(|&c| c <= 64), "{counts:?}");
    assert!(counts.windows(2).all(|w| w[0] <= w[1]), "the count went back: {counts:?}");
}
