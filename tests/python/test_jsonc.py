"""nearfar.jsonc: the commented JSON that nearfar's C++ reader accepts (and convert writes)."""

import pytest

from nearfar import jsonc


def test_comments_go_strings_stay():
    text = '// head "quoted"\n{"a": "//not a comment", /* block\n over lines */ "b": "x\\"/*y*/"} // tail\n'
    assert jsonc.loads(text) == {"a": "//not a comment", "b": 'x"/*y*/'}


def test_blanking_keeps_lines_and_columns():
    text = '{"a": 1, /* two\nlines */ "b": 2}'
    stripped = jsonc.strip_comments(text)
    assert len(stripped) == len(text) and stripped.count("\n") == 1 and stripped.index('"b"') == text.index('"b"')


def test_errors_name_source_line_and_column():
    with pytest.raises(jsonc.JsonError, match=r"^scene.json:3:7: Expecting value"):
        jsonc.loads('// converted\n{"a": 1,\n "b": }', "scene.json")


def test_load_reads_a_file(tmp_path):
    (tmp_path / "s.json").write_text("// Converted by nearfar convert\n// warning: x\n{\"camera\": {}}\n")
    assert jsonc.load(tmp_path / "s.json") == {"camera": {}}
