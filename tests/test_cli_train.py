"""End to end: `qlkb train` and `qlkb convergence` on small budgets, and their bad options."""

from click.testing import CliRunner

from qlkb.cli import main


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)


def test_train_writes_a_kb_and_a_qtable(tmp_path):
    out = tmp_path / "kb.pl"
    res = run("train", "--episodes", 1500, "--seed", 4, "--out", out, "--qtable", tmp_path / "q.json")
    assert res.exit_code == 0, res.output
    assert out.read_text().count("\nrule(") == 19
    assert "kb_meta(episodes, 1500)." in out.read_text()
    assert '"episodes": 1500' in (tmp_path / "q.json").read_text()
    assert "trained 1500 episodes in" in res.output


def test_checkpoints_write_one_kb_each_and_match_a_separate_run(tmp_path):
    res = run("train", "--episodes", 1200, "--checkpoints", "400,800", "--out", tmp_path / "kb_{episodes}.pl")
    assert res.exit_code == 0, res.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["kb_1200.pl", "kb_400.pl", "kb_800.pl"]
    res = run("train", "--episodes", 400, "--out", tmp_path / "alone.pl")
    assert (tmp_path / "alone.pl").read_bytes() == (tmp_path / "kb_400.pl").read_bytes()


def test_every_parameter_is_an_option_and_is_recorded(tmp_path):
    out = tmp_path / "kb.pl"
    res = run("train", "--episodes", 300, "--out", out, "--gamma", 0.8, "--learning-rate", 1,
              "--rad-nz", 0.6, "--speed", 0.4, "--field-length", 5.0, "--exit-update", "end")
    assert res.exit_code == 0, res.output
    text = out.read_text()
    for fact in ("kb_meta(gamma, 0.8).", "kb_meta(learning_rate, '1').", "kb_meta(rad_nz, 0.6).",
                 "kb_meta(speed, 0.4).", "kb_meta(field_length, 5.0).", "kb_meta(exit_update, end)."):
        assert fact in text
    assert "qlkb train --episodes 300 --seed 1 --field-length 5.0 --speed 0.4 --rad-nz 0.6" in text


def test_bad_options_are_usage_errors_not_tracebacks(tmp_path):
    cases = [
        (["train", "--episodes", "0", "--out", tmp_path / "x.pl"], "episodes"),
        (["train", "--gamma", "2", "--out", tmp_path / "x.pl"], "gamma must be in [0, 1]"),
        (["train", "--rad-col", "0.9", "--out", tmp_path / "x.pl"], "rad_col"),
        (["train", "--learning-rate", "fast", "--out", tmp_path / "x.pl"], "learning_rate"),
        (["train", "--episodes", "10", "--checkpoints", "5", "--out", tmp_path / "x.pl"], "{episodes}"),
        (["train", "--episodes", "10", "--checkpoints", "a,b", "--out", tmp_path / "x_{episodes}.pl"], "comma-separated"),
        (["train", "--exit-update", "sometimes", "--out", tmp_path / "x.pl"], "exit-update"),
        (["train"], "--out"),
    ]
    for args, message in cases:
        res = CliRunner().invoke(main, [str(a) for a in args])
        assert res.exit_code == 2, (args, res.output)
        assert message in res.output, (args, res.output)
        assert "Traceback" not in res.output
    assert not (tmp_path / "x.pl").exists()


def test_convergence_compares_learners():
    res = run("convergence", "--episodes", 600, "--checkpoints", 300, "--seeds", "1,2",
              "--learning-rate", "1", "--learning-rate", "1/n", "--exit-update", "carry",
              "--score-episodes", 200)
    assert res.exit_code == 0, res.output
    lines = [l for l in res.output.splitlines() if l.startswith("| 1")]
    assert len(lines) == 8  # 2 rates x 2 seeds x 2 checkpoints


def test_an_unwritable_output_is_a_message_not_a_traceback():
    res = CliRunner().invoke(main, ["train", "--episodes", "50", "--out", "/proc/qlkb/kb.pl"])
    assert res.exit_code == 1 and "Error: /proc/qlkb" in res.output and "Traceback" not in res.output
