# The whole mqa system in one pod: the six components as six containers (the processes of
# deploy/launch/local.yaml), sharing the pod's network and IPC namespaces, so Fast DDS
# uses shared memory between them (MQA_DDS_TRANSPORT unset: shm+udp) and UDP to anyone
# outside the pod.
#
#   podman network create mqa                            (images: deploy/containers/build.sh)
#   podman kube play --network mqa deploy/containers/pod.yaml
#   MQA_DOMAIN_ID=42 build/bin/mqa ask "Is there a key in the bin?"    (host: UDP, multicast)
#   podman run --rm --network mqa -e MQA_DOMAIN_ID=42 localhost/mqa-cli mqa ask "..."
#   podman kube down deploy/containers/pod.yaml; podman network rm mqa
# (without --network, podman 4.3 puts the pod on "podman-default-kube-network": a container
# asking from the same host must join that network; multicast does not cross bridges.)
#
# The same file for a Kubernetes cluster (kubectl apply -f): load the images on the node
# (podman save / ctr images import) or push them to a registry and change `image:`.
# /dev/shm is an in-memory emptyDir shared by every container: Kubernetes gives each
# container its own 64 MB /dev/shm otherwise, too small for seven 16 MiB segments.
apiVersion: v1
kind: Pod
metadata:
  name: mqa
  labels:
    app: mqa
spec:
  restartPolicy: OnFailure
  volumes:
    - name: dshm
      emptyDir:
        medium: Memory
        sizeLimit: 512Mi
  containers:
    - name: sim
      image: localhost/mqa-sim:latest
      imagePullPolicy: IfNotPresent
      command: ["mqa-sim-node"]
      args: ["--config", "deploy/sim.yaml"]
      env:
        - {name: MQA_DOMAIN_ID, value: "42"}
      volumeMounts:
        - {name: dshm, mountPath: /dev/shm}
    - name: ur-driver
      image: localhost/mqa-ur-driver:latest
      imagePullPolicy: IfNotPresent
      command: ["mqa-ur-driver-node"]
      args: ["--config", "deploy/ur_driver.yaml"]
      env:
        - {name: MQA_DOMAIN_ID, value: "42"}
      volumeMounts:
        - {name: dshm, mountPath: /dev/shm}
    - name: perception
      image: localhost/mqa-perception:latest
      imagePullPolicy: IfNotPresent
      command: ["mqa-perception-node"]
      args: ["--config", "deploy/perception.yaml"]
      env:
        - {name: MQA_DOMAIN_ID, value: "42"}
      volumeMounts:
        - {name: dshm, mountPath: /dev/shm}
    - name: graph-store
      image: localhost/mqa-graph-store:latest
      imagePullPolicy: IfNotPresent
      command: ["mqa-graph-store-node"]
      args: ["--config", "deploy/graph_store.yaml"]
      env:
        - {name: MQA_DOMAIN_ID, value: "42"}
      volumeMounts:
        - {name: dshm, mountPath: /dev/shm}
    - name: planner
      image: localhost/mqa-planner:latest
      imagePullPolicy: IfNotPresent
      command: ["mqa-planner-node"]
      args: ["--config", "deploy/planner.yaml"]
      env:
        - {name: MQA_DOMAIN_ID, value: "42"}
      volumeMounts:
        - {name: dshm, mountPath: /dev/shm}
    - name: qa
      image: localhost/mqa-qa:latest
      imagePullPolicy: IfNotPresent
      command: ["mqa-qa-node"]
      args: ["--config", "deploy/qa.yaml"]
      env:
        - {name: MQA_DOMAIN_ID, value: "42"}
      volumeMounts:
        - {name: dshm, mountPath: /dev/shm}
