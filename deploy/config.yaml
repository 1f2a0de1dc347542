# Zero to JupyterHub (z2jh) values for a MEIOSIS Lab class on Kubernetes.
#   helm upgrade --install meiosis jupyterhub/jupyterhub --version 4.x --values deploy/config.yaml
# The single-user image is built from this repository by repo2docker (binder/ holds its files):
#   jupyter-repo2docker --no-run --user-name jovyan --image-name registry.example.org/meiosis-lab:0.1.0 .
# Sizes come from measurement (docs/jupyterhub.md, "Sizing", benchmarks/classroom_sizing.py): one
# student with lab 00, lab 11 and lab 13 open, each at its peak, uses 0.78 GiB (PSS); a lab costs
# 1-17 CPU seconds to run top to bottom and 0.001-0.002 of a core while the student reads.
hub:
  config:
    # Replace with the school's login (e.g. GenericOAuthenticator, LDAPAuthenticator); the dummy
    # authenticator lets anyone in and is for trying the hub only.
    JupyterHub:
      authenticator_class: dummy
    Authenticator:
      allow_all: true

singleuser:
  image:
    name: registry.example.org/meiosis-lab
    tag: "0.1.0"
  # lab 00 is the first page a student sees
  defaultUrl: /lab/tree/meiosis-lab/notebooks/00_welcome.ipynb
  extraEnv:
    MUJOCO_GL: egl
  cpu:
    guarantee: 0.1       # a class mostly reads and types (0.002 of a core idle); labs run in bursts
    limit: 1
  memory:
    guarantee: 800M      # three labs open at their peaks: 0.78 GiB measured
    limit: 2G            # headroom for lab 09's workspace cloud and a restarted kernel
  storage:
    capacity: 1Gi        # the course copy is a few MB; students' notebooks stay small (no widget state)
  # The course reaches each student's home (a persistent volume that hides the image's files) by a
  # start hook, not nbgitpuller: the labs ship inside the image's package, versioned with the code
  # they call, and need no git server reachable from the cluster. The hook copies new files and
  # files the student never changed; a file the student edited is never overwritten.
  lifecycleHooks:
    postStart:
      exec:
        command: ["meiosis-lab", "lab", "--copy-only", "--folder", "/home/jovyan/meiosis-lab"]

cull:
  enabled: true
  timeout: 3600          # stop a server after an hour without activity (its viewer stops with it)
  every: 600

scheduling:
  userScheduler:
    enabled: true        # pack students onto few nodes
