"""Messages a user reads: plain numbers, no Python paths, hints in the language of the input."""
import pytest

from glfx import cli
from glfx.version import __version__


def run(capsys, *argv):
    rc = cli.main(list(argv))
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_version(capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["--version"])
    assert e.value.code == 0 and capsys.readouterr().out.strip() == f"glfx {__version__}"


def test_plain_numbers_and_no_paths(capsys, tmp_path):
    bad = tmp_path / "same.toml"
    bad.write_text('[camera]\neye = [0.0, 0.0, 0.0]\ntarget = [0.0, 0.0, 0.0]\n[environment]\nprocedural = "studio"\n')
    rc, _, err = run(capsys, "plan", str(bad))
    assert rc == 2 and "(0.0, 0.0, 0.0)" in err and "np.float64" not in err
    black = tmp_path / "black.toml"
    black.write_text('[camera]\neye = [0, 0, 4]\n[environment]\nprocedural = "studio"\n[[objects]]\nmesh = "sphere"\n'
                     'material = { type = "glass", absorption_color = [0.0, 0.0, 0.0] }\n')
    rc, _, err = run(capsys, "plan", str(black))
    assert rc == 0 and "warning: Glass absorption_color (0.0, 0.0, 0.0)" in err
    assert ".py" not in err and "np.float64" not in err


def test_toml_scene_without_a_light_gets_a_toml_hint(capsys, tmp_path):
    f = tmp_path / "tl.toml"
    f.write_text('[camera]\neye = [0, 0, 4]\n[environment]\nprocedural = "studio"\n[[objects]]\nmesh = "sphere"\n'
                 'material = { type = "translucent" }\n')
    rc, _, err = run(capsys, "plan", str(f))
    assert rc == 2 and "[[lights]]" in err and "glfx.Light" not in err


def test_check_of_a_missing_folder_says_so(capsys, tmp_path):
    rc, _, err = run(capsys, "check", str(tmp_path / "nosuchdir"))
    assert rc == 2 and "does not exist" in err


def test_option_type_messages_read_well(capsys):
    rc, _, err = run(capsys, "plan", "sphere", "-o", "ior_outside=abc")
    assert "a int" not in err and "a float" not in err


def test_davis_wyman_note_gives_the_real_reason(capsys):
    rc, out, _ = run(capsys, "plan", "torus", "-o", "refraction=davis-wyman", "-o", "thickness=peel")
    assert rc == 0 and "absorbs along the path it marches" in out
    rc, out, _ = run(capsys, "plan", "sphere", "-o", "thickness=peel")
    assert "nothing in this scene calls for it" in out
