# vidx on Kubernetes: an Indexed Job with one pod per shard, then a merge Job.
# Not run on a cluster here; tests/cluster/check_job_manifest.py checks its
# structure (the shard count, JOB_COMPLETION_INDEX, the volumes).
#
#   kubectl apply -f vidx-job.yaml            # both Jobs; the merge waits for all shards
#   kubectl wait --for=condition=complete job/vidx-merge --timeout=24h
#
# Storage: `vidx-videos` is the archive (e.g. NFS), mounted read-only; the
# shard indexes are written on each pod's local disk (an emptyDir) and copied
# to `vidx-results` when the shard ends. SQLite files are never written over
# NFS (see samples/cluster/README.md). The image is built from
# samples/cluster/Containerfile.
apiVersion: batch/v1
kind: Job
metadata:
  name: vidx-shards
  labels: {app: vidx, part: shards}
spec:
  completionMode: Indexed
  completions: 8              # N shards: keep equal to parallelism and to the N in --shard
  parallelism: 8
  backoffLimitPerIndex: 2     # a shard that fails is retried on its own (it resumes)
  maxFailedIndexes: 8
  template:
    metadata:
      labels: {app: vidx, part: shards}
    spec:
      restartPolicy: Never
      containers:
        - name: index
          image: vidx:latest
          command: ["/bin/sh", "-c"]
          args:
            - |
              set -eu
              k=$JOB_COMPLETION_INDEX
              # Resume an earlier attempt of this shard.
              if [ -f /results/shard-$k.db ]; then cp /results/shard-$k.db /local/; fi
              rc=0
              vidx index /videos --shard $k/8 --db /local/shard-$k.db --no-progress -q || rc=$?
              # 1: some video failed (recorded in the shard); it is still published.
              if [ $rc -le 1 ]; then
                cp /local/shard-$k.db /results/shard-$k.db.part && mv /results/shard-$k.db.part /results/shard-$k.db
              fi
              exit $rc
          resources:
            requests: {cpu: "1", memory: 2Gi}
            limits: {memory: 4Gi}
          volumeMounts:
            - {name: videos, mountPath: /videos, readOnly: true}
            - {name: local, mountPath: /local}
            - {name: results, mountPath: /results}
      volumes:
        - name: videos
          persistentVolumeClaim: {claimName: vidx-videos, readOnly: true}
        - name: local
          emptyDir: {sizeLimit: 10Gi}
        - name: results
          persistentVolumeClaim: {claimName: vidx-results}
---
# The merge: waits until every shard has been published, then merges on local
# disk and publishes the merged index.
apiVersion: batch/v1
kind: Job
metadata:
  name: vidx-merge
  labels: {app: vidx, part: merge}
spec:
  completions: 1
  parallelism: 1
  backoffLimit: 3
  template:
    metadata:
      labels: {app: vidx, part: merge}
    spec:
      restartPolicy: OnFailure
      containers:
        - name: merge
          image: vidx:latest
          command: ["/bin/sh", "-c"]
          args:
            - |
              set -eu
              n=8
              until [ "$(ls /results/shard-*.db 2>/dev/null | wc -l)" -ge $n ]; do sleep 30; done
              cp /results/shard-*.db /local/
              if [ -f /results/archive.db ]; then cp /results/archive.db /local/; fi
              vidx merge /local/archive.db /local/shard-*.db
              cp /local/archive.db /results/archive.db.part && mv /results/archive.db.part /results/archive.db
          resources:
            requests: {cpu: "1", memory: 2Gi}
          volumeMounts:
            - {name: local, mountPath: /local}
            - {name: results, mountPath: /results}
      volumes:
        - name: local
          emptyDir: {sizeLimit: 50Gi}
        - name: results
          persistentVolumeClaim: {claimName: vidx-results}
