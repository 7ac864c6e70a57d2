# A DaskCluster for the Dask Kubernetes operator (kubectl apply -f daskcluster.yaml), for tse3gnc
# campaigns (docs/scale.md): 1000 single-core workers from an image with tse3gnc installed. Not run here
# (no Kubernetes on this machine); tests/python/test_campaign_scale_configs.py checks its structure against
# the operator's own make_cluster_spec and its required fields.
apiVersion: kubernetes.dask.org/v1
kind: DaskCluster
metadata:
  name: tse3gnc-mc
spec:
  idleTimeout: 600
  worker:
    replicas: 1000
    spec:
      containers:
        - name: worker
          image: registry.example.org/tse3gnc:0.1.0
          args:
            - dask
            - worker
            - --name
            - $(DASK_WORKER_NAME)
            - --nthreads
            - "1"
            - --dashboard
            - --dashboard-address
            - "8788"
          env:
            - name: OMP_NUM_THREADS
              value: "1"
          resources:
            requests: {cpu: "1", memory: 1Gi}
            limits: {cpu: "1", memory: 1Gi}
          ports:
            - name: http-dashboard
              containerPort: 8788
              protocol: TCP
  scheduler:
    spec:
      containers:
        - name: scheduler
          image: registry.example.org/tse3gnc:0.1.0
          args:
            - dask-scheduler
            - --host
            - 0.0.0.0
          resources:
            requests: {cpu: "2", memory: 4Gi}
            limits: {cpu: "2", memory: 4Gi}
          ports:
            - name: tcp-comm
              containerPort: 8786
              protocol: TCP
            - name: http-dashboard
              containerPort: 8787
              protocol: TCP
          readinessProbe:
            httpGet: {port: http-dashboard, path: /health}
            initialDelaySeconds: 0
            periodSeconds: 1
            timeoutSeconds: 300
          livenessProbe:
            httpGet: {port: http-dashboard, path: /health}
            initialDelaySeconds: 15
            periodSeconds: 20
    service:
      type: ClusterIP
      selector:
        dask.org/cluster-name: tse3gnc-mc
        dask.org/component: scheduler
      ports:
        - name: tcp-comm
          protocol: TCP
          port: 8786
          targetPort: tcp-comm
        - name: http-dashboard
          protocol: TCP
          port: 8787
          targetPort: http-dashboard
