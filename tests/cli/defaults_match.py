"""The sphere app's own defaults are those of data/sphere.yaml, so that `apps/sphere` with no
options runs the scene the docs describe: every key of the file against the default -help prints.

Usage: python3 defaults_match.py APP OPTIONS_FILE WORK_DIR
"""
import re
import subprocess
import sys
import tempfile


def yaml_options(path):
    """key -> value of the options file (one `key: value  # comment` per line)."""
    options = {}
    for line in open(path):
        line = line.split("#", 1)[0].strip()
        if line:
            key, value = (part.strip() for part in line.split(":", 1))
            options[key] = value
    return options


def help_defaults(app, work_dir):
    """-key -> the default -help prints (the value after "formerly", or after the colon)."""
    out = subprocess.run([app, "-help"], cwd=work_dir, capture_output=True, text=True, check=True).stdout
    defaults = {}
    for m in re.finditer(r"^  -(\w+):? <(?:now )?([^:>]*?)(?: : (?:formerly )?([^>]*))?>", out, re.M):
        defaults[m.group(1)] = (m.group(3) if m.group(3) is not None else m.group(2)).strip()
    return defaults


def same(file_value, default):
    try:  # -help prints reals with %g, a list by its first entry
        return abs(float(file_value.split(",")[0]) - float(default)) <= 1e-12 * abs(float(default))
    except ValueError:
        return file_value.lower() == default.lower()


def main(app, options_file, work_dir):
    with tempfile.TemporaryDirectory(dir=work_dir) as cwd:
        defaults = help_defaults(app, cwd)
    differ = []
    for key, value in yaml_options(options_file).items():
        if key not in defaults:
            differ.append(f"-{key}: in {options_file}, not listed by -help")
        elif not same(value, defaults[key]):
            differ.append(f"-{key}: {value} in {options_file}, default {defaults[key]}")
    for line in differ:
        print(line)
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
