# mqa with one pod per component, as on a cluster whose pods share no memory and whose
# network routes no multicast: every participant uses UDP only (MQA_DDS_TRANSPORT=udp) and
# finds the others through a Fast DDS discovery server, named by host name
# (MQA_DISCOVERY_SERVER=mqa-discovery:11811, resolved to IPv4 when each participant starts).
#
# podman (images: deploy/containers/build.sh), on a network with DNS between pods:
#   podman network create mqa
#   podman kube play --network mqa deploy/containers/pods-udp.yaml
#   podman run --rm --network mqa -e MQA_DOMAIN_ID=42 -e MQA_DDS_TRANSPORT=udp \
#     -e MQA_DISCOVERY_SERVER=mqa-discovery:11811 localhost/mqa-cli mqa ask "Is there a key in the bin?"
#   podman kube down deploy/containers/pods-udp.yaml
# (podman resolves a pod by its name; a cluster resolves the Service mqa-discovery at the end
# of this file, which podman kube play 4.3 ignores.)
#
# Several hosts: run this file's pods on any machines whose addresses reach each other
# (hostNetwork: true on each pod, or a cluster network), and point MQA_DISCOVERY_SERVER at
# the machine or Service running mqa-discovery.
apiVersion: v1
kind: Pod
metadata:
  name: mqa-discovery
  labels: {app: mqa, component: discovery}
spec:
  restartPolicy: OnFailure
  containers:
    - name: discovery
      image: localhost/mqa-discovery:latest
      imagePullPolicy: IfNotPresent
      # fast-discovery-server -i 0 -l 0.0.0.0 -p 11811, with SIGTERM turned into SIGINT
      command: ["mqa-discovery-server"]
      args: ["-i", "0", "-l", "0.0.0.0", "-p", "11811"]
      ports:
        - {containerPort: 11811, protocol: UDP}
---
apiVersion: v1
kind: Pod
metadata:
  name: mqa-sim
  labels: {app: mqa, component: sim}
spec:
  restartPolicy: OnFailure
  containers:
    - name: sim
      image: localhost/mqa-sim:latest
      imagePullPolicy: IfNotPresent
      command: ["mqa-sim-node"]
      args: ["--config", "deploy/sim.yaml"]
      env:
        - {name: MQA_DOMAIN_ID, value: "42"}
        - {name: MQA_DDS_TRANSPORT, value: "udp"}
        - {name: MQA_DISCOVERY_SERVER, value: "mqa-discovery:11811"}
---
apiVersion: v1
kind: Pod
metadata:
  name: mqa-ur-driver
  labels: {app: mqa, component: ur-driver}
spec:
  restartPolicy: OnFailure
  containers:
    - name: ur-driver
      image: localhost/mqa-ur-driver:latest
      imagePullPolicy: IfNotPresent
      command: ["mqa-ur-driver-node"]
      args: ["--config", "deploy/ur_driver.yaml"]
      env:
        - {name: MQA_DOMAIN_ID, value: "42"}
        - {name: MQA_DDS_TRANSPORT, value: "udp"}
        - {name: MQA_DISCOVERY_SERVER, value: "mqa-discovery:11811"}
---
apiVersion: v1
kind: Pod
metadata:
  name: mqa-perception
  labels: {app: mqa, component: perception}
spec:
  restartPolicy: OnFailure
  containers:
    - name: perception
      image: localhost/mqa-perception:latest
      imagePullPolicy: IfNotPresent
      command: ["mqa-perception-node"]
      args: ["--config", "deploy/perception.yaml"]
      env:
        - {name: MQA_DOMAIN_ID, value: "42"}
        - {name: MQA_DDS_TRANSPORT, value: "udp"}
        - {name: MQA_DISCOVERY_SERVER, value: "mqa-discovery:11811"}
---
apiVersion: v1
kind: Pod
metadata:
  name: mqa-graph-store
  labels: {app: mqa, component: graph-store}
spec:
  restartPolicy: OnFailure
  containers:
    - name: graph-store
      image: localhost/mqa-graph-store:latest
      imagePullPolicy: IfNotPresent
      command: ["mqa-graph-store-node"]
      args: ["--config", "deploy/graph_store.yaml"]
      env:
        - {name: MQA_DOMAIN_ID, value: "42"}
        - {name: MQA_DDS_TRANSPORT, value: "udp"}
        - {name: MQA_DISCOVERY_SERVER, value: "mqa-discovery:11811"}
---
apiVersion: v1
kind: Pod
metadata:
  name: mqa-planner
  labels: {app: mqa, component: planner}
spec:
  restartPolicy: OnFailure
  containers:
    - name: planner
      image: localhost/mqa-planner:latest
      imagePullPolicy: IfNotPresent
      command: ["mqa-planner-node"]
      args: ["--config", "deploy/planner.yaml"]
      env:
        - {name: MQA_DOMAIN_ID, value: "42"}
        - {name: MQA_DDS_TRANSPORT, value: "udp"}
        - {name: MQA_DISCOVERY_SERVER, value: "mqa-discovery:11811"}
---
apiVersion: v1
kind: Pod
metadata:
  name: mqa-qa
  labels: {app: mqa, component: qa}
spec:
  restartPolicy: OnFailure
  containers:
    - name: qa
      image: localhost/mqa-qa:latest
      imagePullPolicy: IfNotPresent
      command: ["mqa-qa-node"]
      args: ["--config", "deploy/qa.yaml"]
      env:
        - {name: MQA_DOMAIN_ID, value: "42"}
        - {name: MQA_DDS_TRANSPORT, value: "udp"}
        - {name: MQA_DISCOVERY_SERVER, value: "mqa-discovery:11811"}
---
# For a Kubernetes cluster: the discovery server's stable name.
apiVersion: v1
kind: Service
metadata:
  name: mqa-discovery
spec:
  selector: {app: mqa, component: discovery}
  ports:
    - {name: discovery, port: 11811, targetPort: 11811, protocol: UDP}
