//! The third-party readers of the harness are installed, at the pinned versions, and work.
//! The exporter tests rely on them; this test fails rather than let them skip silently.

mod common;
use common::*;

use std::process::Command;

#[test]
#[ignore = "needs the validators that scripts/test.sh installs"]
fn python_readers_are_the_pinned_versions() {
    let py = validator_python();
    let script = "import cadquery, ezdxf, numpy, shapely, OCP\n\
                  from importlib.metadata import version\n\
                  print(cadquery.__version__, ezdxf.__version__, version('cadquery-ocp'), \
                  numpy.__version__, shapely.__version__)\n\
                  doc = ezdxf.new('R2000'); doc.modelspace().add_circle((0, 0), 4.5)\n\
                  assert len(doc.audit().errors) == 0\n\
                  box = cadquery.Workplane().box(10, 20, 30).val()\n\
                  assert box.isValid() and abs(box.Volume() - 6000.0) < 1e-6\n";
    let o = Command::new(&py)
        .args(["-c", script])
        .output()
        .expect("python runs");
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Vec<&str> = out.split_whitespace().collect();
    assert_eq!(v.first().copied(), Some("2.8.0"), "cadquery version: {out}");
    assert_eq!(v.get(1).copied(), Some("1.4.5"), "ezdxf version: {out}");
    assert!(
        v.get(2).is_some_and(|s| s.starts_with("7.9.3")),
        "OCCT version: {out}"
    );
    assert_eq!(v.get(3).copied(), Some("2.4.6"), "numpy version: {out}");
    assert_eq!(v.get(4).copied(), Some("2.2.0"), "shapely version: {out}");
}

#[test]
#[ignore = "needs the validators that scripts/test.sh installs"]
fn gltf_validator_loads() {
    let nm = validator_node_modules();
    let o = Command::new("node")
        .current_dir(nm.parent().expect("npm folder"))
        .args(["-e", "console.log(require('gltf-validator').version())"])
        .output()
        .expect("node runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).starts_with("2.0.0"));
}

#[test]
#[ignore = "needs the validators that scripts/test.sh installs"]
fn document_tools_run() {
    for (tool, arg) in [
        ("qpdf", "--version"),
        ("pdftoppm", "-v"),
        ("rsvg-convert", "--version"),
    ] {
        let o = Command::new(tool).arg(arg).output();
        assert!(o.is_ok_and(|o| o.status.success()), "{tool} does not run");
    }
}
