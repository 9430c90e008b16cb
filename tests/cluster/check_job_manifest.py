#!/usr/bin/env python3
"""Checks the structure of samples/cluster/vidx-job.yaml (it is not run on a
cluster here): an Indexed Job whose shard count agrees everywhere, whose pods
take their shard from JOB_COMPLETION_INDEX and write SQLite only on local
disk, and a merge Job that reads what the shards publish.

    check_job_manifest.py MANIFEST [CONTAINERFILE]
"""
import re
import sys

import yaml


def fail(message):
    print("vidx-job.yaml: " + message)
    sys.exit(1)


def pod(job):
    spec = job["spec"]["template"]["spec"]
    if spec.get("restartPolicy") not in ("Never", "OnFailure"):
        fail(job["metadata"]["name"] + ": a Job's restartPolicy must be Never or OnFailure")
    volumes = {v["name"]: v for v in spec.get("volumes", [])}
    for c in spec["containers"]:
        for m in c.get("volumeMounts", []):
            if m["name"] not in volumes:
                fail("container %s mounts an undeclared volume %s" % (c["name"], m["name"]))
    return spec, volumes


def script(container):
    return "\n".join(container.get("command", []) + container.get("args", []))


def mount_of(container, volume):
    for m in container.get("volumeMounts", []):
        if m["name"] == volume:
            return m["mountPath"]
    return None


def check_shards(job):
    spec = job["spec"]
    if spec.get("completionMode") != "Indexed":
        fail("the shard Job must be completionMode: Indexed (JOB_COMPLETION_INDEX)")
    n = spec.get("completions")
    if not isinstance(n, int) or n < 1 or spec.get("parallelism", n) > n:
        fail("completions must be a positive count of shards, parallelism at most that")
    pspec, volumes = pod(job)
    c = pspec["containers"][0]
    text = script(c)
    shard = re.search(r"--shard\s+\$\{?(\w+)\}?/(\d+)", text)
    if not shard:
        fail("the shard container must run `vidx index ... --shard $K/N`")
    if shard.group(1) not in ("JOB_COMPLETION_INDEX", "k"):
        fail("--shard must take K from JOB_COMPLETION_INDEX")
    if shard.group(1) == "k" and not re.search(r"\bk=\$\{?JOB_COMPLETION_INDEX\}?", text):
        fail("k must be set from JOB_COMPLETION_INDEX")
    if int(shard.group(2)) != n:
        fail("--shard K/%s does not match completions: %d" % (shard.group(2), n))
    db = re.search(r"--db\s+(\S+)", text)
    local = mount_of(c, "local")
    if not db or not local or not db.group(1).startswith(local + "/"):
        fail("the shard index (--db) must be on the pod's local volume")
    if "emptyDir" not in volumes["local"]:
        fail("the local volume must be an emptyDir (local disk), not network storage")
    videos = [m for m in c["volumeMounts"] if m["name"] == "videos"]
    if not videos or not videos[0].get("readOnly"):
        fail("the videos must be mounted read-only")
    results = mount_of(c, "results")
    if not results or results + "/shard-" not in text:
        fail("the shard must publish its index to the results volume")
    return n


def check_merge(job, n):
    pspec, volumes = pod(job)
    c = pspec["containers"][0]
    text = script(c)
    m = re.search(r"vidx merge\s+(\S+)\s+(\S+)", text)
    local = mount_of(c, "local")
    if not m or not m.group(1).startswith(local + "/"):
        fail("the merge must write its index on local disk")
    if not re.search(r"-ge \$n|-ge %d" % n, text) or not re.search(r"\bn=%d\b" % n, text):
        fail("the merge must wait for all %d shards" % n)
    if "emptyDir" not in volumes["local"]:
        fail("the merge's local volume must be an emptyDir")


def main():
    docs = [d for d in yaml.safe_load_all(open(sys.argv[1])) if d]
    jobs = {d["metadata"]["name"]: d for d in docs}
    for d in docs:
        if d.get("apiVersion") != "batch/v1" or d.get("kind") != "Job":
            fail("every document must be a batch/v1 Job")
    shard_jobs = [d for d in docs if d["spec"].get("completionMode") == "Indexed"]
    if len(shard_jobs) != 1 or "vidx-merge" not in jobs:
        fail("expected one Indexed shard Job and the vidx-merge Job")
    n = check_shards(shard_jobs[0])
    check_merge(jobs["vidx-merge"], n)
    images = {c["image"] for d in docs for c in d["spec"]["template"]["spec"]["containers"]}
    if len(images) != 1:
        fail("both Jobs must use the same image")
    if len(sys.argv) > 2:
        text = open(sys.argv[2]).read()
        if "-t " + images.pop() not in text:
            fail("the Containerfile's build line must tag the image the Jobs use")
    print("vidx-job.yaml: %d shards, merge job, local SQLite, read-only videos: ok" % n)


if __name__ == "__main__":
    main()
