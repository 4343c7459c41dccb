# A fathom sweep as a Kubernetes Indexed Job: one pod per shard of the sweep.
#
#   kubectl apply -f deploy/k8s/sweep-job.yaml
#   # when the Job is complete, once (any pod or machine that mounts the results volume):
#   fathom merge -o /results /results/results.shard-*-of-16.csv
#
# Parameters: SHARDS must equal `completions`; FATHOM_SCENE is the scene file inside the
# image or on the mounted volume; FATHOM_SWEEP_ARGS are passed to `fathom sweep` as they are
# (the same for every pod). The image is yours: any image with the `fathom` binary on PATH.
# tests/k8s/check_manifest.py parses this file and checks its command against
# `fathom sweep --help`.
apiVersion: batch/v1
kind: Job
metadata:
  name: fathom-sweep
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: sweep
          image: fathom:latest
          env:
            - name: SHARDS
              value: "16"
            - name: FATHOM_SCENE
              value: /scenes/paper_full_vehicle.toml
            - name: FATHOM_SWEEP_ARGS
              value: "--seeds 1000 --uncertainty 0,20,40 --threads 1"
          command:
            - sh
            - -c
            - >-
              fathom sweep "$FATHOM_SCENE" $FATHOM_SWEEP_ARGS
              --shard "$JOB_COMPLETION_INDEX/$SHARDS" -o /results --quiet --resume
          resources:
            requests:
              cpu: "1"
          volumeMounts:
            - name: results
              mountPath: /results
            - name: scenes
              mountPath: /scenes
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: fathom-results
        - name: scenes
          configMap:
            name: fathom-scenes
