# curvetrace batch as a Kubernetes Indexed Job: pod k gets JOB_COMPLETION_INDEX=k
# and renders shard k of CURVETRACE_SHARD_COUNT; all pods write into one shared
# volume, each with its own manifest (manifest-<k>-of-<N>.json).
#
#   kubectl apply -f scripts/k8s-indexed-job.yaml
#   kubectl wait --for=condition=complete job/curvetrace-batch --timeout=1h
#
# Before applying: build and push an image with curvetrace in it (see the README,
# "Sheets and batch rendering"), put the scenes on the volume, and keep
# CURVETRACE_SHARD_COUNT equal to spec.completions (Kubernetes does not tell a
# pod how many completions its Job has).
apiVersion: batch/v1
kind: Job
metadata:
  name: curvetrace-batch
  labels:
    app: curvetrace
spec:
  completionMode: Indexed
  completions: 4          # number of shards
  parallelism: 4          # pods running at once
  backoffLimit: 8         # retries over the whole Job; --resume skips finished inputs on retry
  template:
    metadata:
      labels:
        app: curvetrace
    spec:
      restartPolicy: OnFailure
      containers:
        - name: render
          image: registry.example.com/curvetrace:0.1.0   # replace with your image
          workingDir: /data
          command: ["sh", "-c"]
          args:
            - >-
              exec curvetrace batch scenes/*.json scenes/sheets/*.json
              --out-dir /data/out --threads 4 --resume
          env:
            - name: CURVETRACE_SHARD_COUNT
              value: "4"           # must equal spec.completions
          resources:
            requests:
              cpu: "4"
              memory: 2Gi
            limits:
              cpu: "4"
              memory: 4Gi
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: curvetrace-data   # ReadWriteMany, holding scenes/ and receiving out/
