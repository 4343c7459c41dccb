"""Parse deploy/k8s/sweep-job.yaml and check that it runs what `fathom sweep` accepts.

Usage: python tests/k8s/check_manifest.py FATHOM_BIN   (needs PyYAML)
Checks: an Indexed batch/v1 Job whose completions equal its SHARDS; the container command
runs `fathom sweep` with --shard "$JOB_COMPLETION_INDEX/$SHARDS"; every option in the
command and in FATHOM_SWEEP_ARGS is one `fathom sweep --help` lists.
"""
import re
import shlex
import subprocess
import sys

import yaml

bin_path = sys.argv[1]
with open("deploy/k8s/sweep-job.yaml", encoding="utf-8") as f:
    job = yaml.safe_load(f)
assert job["apiVersion"] == "batch/v1" and job["kind"] == "Job", job["kind"]
spec = job["spec"]
assert spec["completionMode"] == "Indexed", spec["completionMode"]
(container,) = spec["template"]["spec"]["containers"]
env = {e["name"]: e["value"] for e in container["env"]}
assert int(env["SHARDS"]) == spec["completions"], (env["SHARDS"], spec["completions"])
command = container["command"]
assert command[:2] == ["sh", "-c"], command
script = command[2]
assert '--shard "$JOB_COMPLETION_INDEX/$SHARDS"' in script, script
words = shlex.split(script.replace("$FATHOM_SWEEP_ARGS", env["FATHOM_SWEEP_ARGS"]))
assert words[:2] == ["fathom", "sweep"], words
help_text = subprocess.run(
    [bin_path, "sweep", "--help"], check=True, capture_output=True, text=True
).stdout
known = set(re.findall(r"(--[a-z][a-z-]*)", help_text)) | {"-o"}
used = [w for w in words if w.startswith("-")]
unknown = [w for w in used if w not in known]
assert not unknown, f"options fathom sweep does not have: {unknown}"
print(f"k8s: {len(used)} options of the manifest's command are fathom sweep's: {' '.join(used)}")
