# `dockpilot bench park` as a Kubernetes Indexed Job: one pod per shard, JOB_COMPLETION_INDEX
# (set by the Job controller for completionMode: Indexed) picks the shard, and every shard writes
# its JSON to a shared volume; the merge Job joins them (docs/bench_park.md). On paper: written
# without a cluster to try it on. The image is docker/Dockerfile (the runtime stage: the Debian
# package, dockpilot on the PATH, the standard scenes in /usr/share/dockpilot);
# push it where the cluster can pull it and set `image` below.
#   kubectl apply -f docker/bench-park.k8s.yaml -l bench-park/step=shards   # PVC + shard Job
#   kubectl wait --for=condition=complete job/bench-park-shards --timeout=2h
#   kubectl apply -f docker/bench-park.k8s.yaml -l bench-park/step=merge    # the merge Job
#   kubectl wait --for=condition=complete job/bench-park-merge && kubectl logs job/bench-park-merge
# SHARDS must equal spec.completions; change both together. Keep the run options identical in
# every pod: the merge refuses shards whose configs differ.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: bench-park-results
  labels: {bench-park/step: shards}
spec:
  accessModes: ["ReadWriteMany"]  # every shard pod writes its own file
  resources:
    requests:
      storage: 1Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: bench-park-shards
  labels: {bench-park/step: shards}
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimitPerIndex: 1  # a failed shard is retried once on its own
  template:
    spec:
      restartPolicy: Never
      # The image runs as the unprivileged user dockpilot; a freshly provisioned volume is
      # root's, so the shards (and the merge) write their JSON as root, as compose does.
      securityContext: {runAsUser: 0}
      containers:
        - name: bench
          image: dockpilot:latest
          env:
            - name: SHARDS
              value: "8"
            - name: BENCH_ARGS
              value: "--planners cascade --runs 3 --budget-ms 2000"
          command: ["sh", "-c"]
          args:
            - >-
              dockpilot bench park $BENCH_ARGS
              --shard "$JOB_COMPLETION_INDEX/$SHARDS"
              --json "/results/shard-$JOB_COMPLETION_INDEX.json"
          resources:
            # Single-threaded and deterministic: one core per shard; timings are wall clock, so
            # an overcommitted node inflates the planning times, not the outcomes.
            requests: {cpu: "1", memory: 512Mi}
            limits: {cpu: "1", memory: 1Gi}
          volumeMounts:
            - {name: results, mountPath: /results}
      volumes:
        - name: results
          persistentVolumeClaim: {claimName: bench-park-results}
---
# Apply after bench-park-shards completed (-l bench-park/step=merge): joins the shards into /results/bench_park.json and
# /results/bench_park.md (summary recomputed from the rows).
apiVersion: batch/v1
kind: Job
metadata:
  name: bench-park-merge
  labels: {bench-park/step: merge}
spec:
  template:
    spec:
      restartPolicy: Never
      # The image runs as the unprivileged user dockpilot; a freshly provisioned volume is
      # root's, so the shards (and the merge) write their JSON as root, as compose does.
      securityContext: {runAsUser: 0}
      containers:
        - name: merge
          image: dockpilot:latest
          command: ["sh", "-c"]
          args:
            - >-
              dockpilot bench park --merge /results/shard-*.json
              --json /results/bench_park.json --markdown /results/bench_park.md
          volumeMounts:
            - {name: results, mountPath: /results}
      volumes:
        - name: results
          persistentVolumeClaim: {claimName: bench-park-results}
