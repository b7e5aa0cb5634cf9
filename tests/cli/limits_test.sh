#!/usr/bin/env bash
# Adversarial inputs through the CLI (README "Limits"): each case generates its input in a
# temporary folder (nothing huge is committed), runs `asymov` under `ulimit -v` (so a limit
# that does not hold ends in a failed allocation, not a machine out of memory) and checks the
# exit status and the located message. Registered by tests/CMakeLists.txt as cli.limits.CASE.
#
#   limits_test.sh ASYMOV CASE
set -u
ASYMOV=$1 CASE=$2
DATA=$(cd "$(dirname "$0")/../data" && pwd)
ASSETS=$(cd "$(dirname "$0")/../../assets" && pwd)
FB=$ASSETS/scenarios/forklifts-blocked/scenario.yaml
TMP=$(mktemp -d "${TMPDIR:-/tmp}/asymov-limits.XXXXXX") || exit 2
trap 'rm -rf "$TMP"' EXIT
cd "$TMP" || exit 2

# A world with one static body whose shape is $1 (YAML flow text).
world() { printf 'name: w\nstatic:\n  - name: a\n    shapes:\n      - %s\n' "$1" >w.yaml; }

# A domain with one action $1 (PDDL text) over objects of type o, and a problem p.pddl with $2
# objects o0 o1 ... and (p o_i) for each.
ground() {
  printf '(define (domain big) (:requirements :adl :typing) (:types o)\n' >d.pddl
  printf '  (:predicates (p ?x - o) (q ?x ?y - o) (g))\n  %s)\n' "$1" >>d.pddl
  {
    printf '(define (problem big) (:domain big) (:objects\n'
    awk -v n="$2" 'BEGIN { for (i = 0; i < n; i++) printf "o%d\n", i }'
    printf ' - o) (:init\n'
    awk -v n="$2" 'BEGIN { for (i = 0; i < n; i++) printf "(p o%d)\n", i }'
    printf ') (:goal (g)))\n'
  } >p.pddl
}

# expect RC REGEX -- ARGS...: runs asymov with ARGS under a 3 GiB address-space limit.
expect() {
  local rc=$1 re=$2
  shift 3
  (ulimit -v $((3 << 20)) && exec "$ASYMOV" "$@") >out.txt 2>&1 </dev/null
  local got=$?
  echo "asymov $*"
  echo "exit status: $got (expected $rc)"
  head -c 4000 out.txt
  local fail=0
  [[ $got == "$rc" ]] || { echo "FAIL: exit status $got, expected $rc"; fail=1; }
  grep -Eq -- "$re" out.txt || { echo "FAIL: output does not match /$re/"; fail=1; }
  return $fail
}

case $CASE in
  pddl_million_objects)
    # 10^6 objects parse in linear time (a duplicate check that scanned the list was
    # quadratic: hours); the task grounds over the two objects of the other type.
    printf '(define (domain big) (:requirements :strips :typing) (:types o t)
      (:predicates (p ?x - o) (at ?t - t) (g))
      (:action go :parameters (?t - t) :precondition (at ?t) :effect (g)))\n' >d.pddl
    {
      printf '(define (problem big) (:domain big) (:objects t1 t2 - t\n'
      awk 'BEGIN { for (i = 0; i < 1000000; i++) printf "o%d\n", i }'
      printf ' - o) (:init (at t1)) (:goal (g)))\n'
    } >p.pddl
    expect 0 '^\(go t1\)$' -- pddl-plan d.pddl p.pddl
    ;;
  pddl_duplicate_object_among_million)
    printf '(define (domain big) (:requirements :strips :typing) (:types o)
      (:predicates (g)) (:action go :parameters () :precondition () :effect (g)))\n' >d.pddl
    {
      printf '(define (problem big) (:domain big) (:objects\n'
      awk 'BEGIN { for (i = 0; i < 1000000; i++) printf "o%d\n", i; print "o17" }'
      printf ' - o) (:init) (:goal (g)))\n'
    } >p.pddl
    expect 30 "p\.pddl:1000002:1: duplicate object 'o17'" -- pddl-plan d.pddl p.pddl
    ;;
  pddl_forall_precondition)
    # (forall (?x ?y)) over 10^5 objects is 10^10 formula nodes: refused from the count,
    # before one is made (it used to make 5 million first: 25 s and 1.2 GB at 10^6 objects).
    ground '(:action a :parameters () :precondition (forall (?x ?y - o) (q ?x ?y)) :effect (g))' 100000
    expect 34 '^d\.pddl:3:[0-9]+: quantifier expansion exceeds 5000000 formula nodes \(the limit; --max-formula-nodes\)' -- pddl-plan d.pddl p.pddl
    ;;
  pddl_forall_effect)
    # A forall effect over 10^5 objects in each of 10^5 operators: 10^10 facts, counted on the
    # initial facts before the fixpoint.
    ground '(:action a :parameters (?x - o) :precondition (p ?x) :effect (and (g) (forall (?y - o) (q ?x ?y))))' 100000
    expect 34 '^d\.pddl:3:3: more than 5000000 reachable ground facts \(the limit; --max-ground-facts\)' -- pddl-plan d.pddl p.pddl
    ;;
  pddl_two_free_parameters)
    ground '(:action a :parameters (?x ?y - o) :precondition (p ?x) :effect (q ?x ?y))' 100000
    expect 34 '^d\.pddl:3:3: more than 5000000 reachable ground operators \(the limit; --max-ground-operators\)' -- pddl-plan d.pddl p.pddl
    ;;
  pddl_ground_flags)
    # Each grounding limit has a flag (and an environment variable); the defaults otherwise.
    ground '(:action a :parameters (?x - o) :precondition (p ?x) :effect (and (g) (forall (?y - o) (when (p ?y) (q ?x ?y)))))' 100
    expect 34 'more than 50 reachable ground operators \(the limit; --max-ground-operators\)' -- pddl-plan d.pddl p.pddl --max-ground-operators 50 &&
      expect 34 'more than 500 reachable ground facts \(the limit; --max-ground-facts\)' -- pddl-plan d.pddl p.pddl --max-ground-facts 500 &&
      ASYMOV_GROUND_MAX_FACTS=500 expect 34 'more than 500 reachable ground facts' -- pddl-plan d.pddl p.pddl &&
      expect 34 'more than 5000 effects and conditions in all \(the limit; --max-ground-size\)' -- pddl-plan d.pddl p.pddl --max-ground-size 5000 &&
      expect 35 'max-ground-facts' -- pddl-plan d.pddl p.pddl --max-ground-facts 0 &&
      expect 0 '^\(a o[0-9]+\)$' -- pddl-plan d.pddl p.pddl &&
      ground '(:action a :parameters () :precondition (forall (?x - o) (p ?x)) :effect (g))' 100 &&
      expect 34 '^d\.pddl:3:[0-9]+: quantifier expansion exceeds 10 formula nodes \(the limit; --max-formula-nodes\)' -- pddl-plan d.pddl p.pddl --max-formula-nodes 10 &&
      expect 0 '^\(a\)$' -- pddl-plan d.pddl p.pddl
    ;;
  pddl_ground_memory)
    # --memory-limit bounds grounding too (what it builds, counted): exit 21, located.
    ground '(:action a :parameters (?x - o) :precondition (p ?x) :effect (and (g) (q ?x ?x)))' 5000
    expect 21 "^d\.pddl:3:3: memory limit of 1 MB reached while grounding action 'a' \(about 1 MB" -- pddl-plan d.pddl p.pddl --memory-limit 1 &&
      ground '(:action a :parameters (?x - o) :precondition (p ?x) :effect (and (g) (q ?x ?x)))' 100000 &&
      expect 21 '^p\.pddl:[0-9]+:[0-9]+: memory limit of 1 MB reached while reading the initial state' -- pddl-plan d.pddl p.pddl --memory-limit 1 &&
      expect 0 '^\(a o[0-9]+\)$' -- pddl-plan d.pddl p.pddl --memory-limit 100
    ;;
  plan_ground_flag)
    # `plan SCENARIO` (the hybrid planner) takes the same flags, passed to its loader as
    # options (they win over the environment, which only gives the defaults).
    expect 34 '^/.*/forklifts-blocked/domain\.pddl:[0-9]+:[0-9]+: more than 3 reachable ground operators \(the limit; --max-ground-operators\)' -- plan "$FB" --max-ground-operators 3 &&
      ASYMOV_GROUND_MAX_OPERATORS=5000000 expect 34 'more than 3 reachable ground operators' -- plan "$FB" --max-ground-operators 3 &&
      ASYMOV_GROUND_MAX_OPERATORS=3 expect 34 'more than 3 reachable ground operators' -- plan "$FB" &&
      expect 34 'more than 10 reachable ground facts \(the limit; --max-ground-facts\)' -- plan "$FB" --max-ground-facts 10
    ;;
  world_triangles)
    # All the meshes of one world together; the error at the shape that passes the limit.
    awk 'BEGIN { for (i = 0; i < 3002; i++) printf "v %d %d 0\n", i / 2, i % 2;
                 for (i = 1; i <= 3000; i++) printf "f %d %d %d\n", i, i + 1, i + 2 }' >strip.obj
    printf 'name: w\nstatic:\n  - name: a\n    shapes:\n      - mesh: strip.obj\n' >w.yaml
    printf '  - name: b\n    pose: {xyz: [0, 5, 0]}\n    shapes:\n      - mesh: strip.obj\n' >>w.yaml
    expect 34 "^w\.yaml:9:15: the world's meshes have more than 5 000 triangles in all by here \(the limit; --max-world-triangles" -- check w.yaml --max-world-triangles 5000 &&
      ASYMOV_MESH_MAX_WORLD_TRIANGLES=5000 expect 34 '^w\.yaml:9:15: .*more than 5 000 triangles in all' -- check w.yaml &&
      expect 0 'triangles: 6000' -- check w.yaml
    ;;
  urdf_huge_number)
    printf '<robot name="r">\n  <link name="a">\n    <collision>\n      <origin xyz="0 0 2e6"/>\n' >r.urdf
    printf '      <geometry><box size="1 1 1"/></geometry>\n    </collision>\n  </link>\n</robot>\n' >>r.urdf
    printf 'name: w\nrobots:\n  - name: r\n    base: fixed\n    urdf: r.urdf\n' >w.yaml
    expect 34 "r\.urdf:4:24: link 'a': <origin> xyz: '2e6' is beyond \+-1e6 \(the limit\)" -- check w.yaml
    ;;
  yaml_million_commas)
    # 8 MiB of commas: 8 million null nodes for yaml-cpp (gigabytes, minutes) — refused by
    # the node count before yaml-cpp sees it.
    { printf 'name: w\nstatic: ['; head -c $((8 << 20)) /dev/zero | tr '\0' ','; printf ']\n'; } >w.yaml
    expect 34 '^w\.yaml:2:[0-9]+: more than 1000000 YAML nodes by here \(the limit' -- check w.yaml
    ;;
  yaml_deep_nesting)
    { printf 'name: w\nstatic: '; head -c 100000 /dev/zero | tr '\0' '['; } >w.yaml
    expect 34 '^w\.yaml:2:[0-9]+: YAML nested deeper than [0-9]+ levels' -- check w.yaml
    ;;
  yaml_dev_zero)
    expect 34 '^/dev/zero: file is over the limit of 16 MiB' -- check /dev/zero
    ;;
  yaml_many_errors)
    # 100 000 broken bodies: the first 100 errors, then one line, quickly.
    { printf 'name: w\nstatic:\n'; awk 'BEGIN { for (i = 0; i < 100000; i++) print "  - 1" }'; } >w.yaml
    expect 30 'too many errors \(100\); the rest of the file is not checked' -- check w.yaml &&
      [[ $(wc -l <out.txt) -le 101 ]] || { echo "FAIL: more than 101 lines"; exit 1; }
    ;;
  world_huge_number)
    world '{box: [1, 1e300, 1]}'
    expect 34 '^w\.yaml:5:19: box size is 1e300; expected a number within \+-1e6 \(the limit\)' -- check w.yaml
    ;;
  world_huge_pose)
    printf 'name: w\nstatic:\n  - name: a\n    pose: {xyz: [0, 0, -2e7]}\n    shapes: [{box: [1, 1, 1]}]\n' >w.yaml
    expect 34 '^w\.yaml:4:24: xyz is -2e7; expected a number within \+-1e6' -- check w.yaml
    ;;
  world_nan_scale)
    cp "$DATA/meshes/block.obj" .
    world '{mesh: block.obj, scale: .nan}'
    expect 30 '^w\.yaml:5:34: scale is \.nan; expected a finite number' -- check w.yaml
    ;;
  scenario_huge_seed)
    world '{box: [1, 1, 1]}'
    printf 'name: s\nworld: w.yaml\nplanner: {seed: 1e30}\n' >s.yaml
    expect 30 "^s\.yaml:3:17: seed must be a non-negative integer, got '1e30'. expected a whole number" -- check s.yaml
    ;;
  mesh_ten_million_triangles)
    # A binary PLY declaring 10^7 faces (130 MB, sparse): assimp reads it in the importer
    # process, whose count is refused before a single triangle is copied.
    {
      printf 'ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n'
      printf 'property float y\nproperty float z\nelement face 10000000\n'
      printf 'property list uchar int vertex_indices\nend_header\n'
    } >big.ply
    truncate -s $((130 << 20)) big.ply
    world '{mesh: big.ply}'
    expect 34 "^w\.yaml:5:16: cannot load mesh 'big\.ply': .*big\.ply: mesh has more than 2 000 000 triangles \(the limit" -- check w.yaml
    ;;
  mesh_triangle_flag)
    awk 'BEGIN { for (i = 0; i < 3002; i++) printf "v %d %d 0\n", i / 2, i % 2;
                 for (i = 1; i <= 3000; i++) printf "f %d %d %d\n", i, i + 1, i + 2 }' >strip.obj
    world '{mesh: strip.obj}'
    expect 34 'strip\.obj: mesh has more than 1 000 triangles \(the limit' -- check w.yaml --max-triangles 1000 &&
      ASYMOV_MESH_MAX_TRIANGLES=2000 expect 34 'more than 2 000 triangles' -- check w.yaml &&
      expect 0 'triangles: 3000' -- check w.yaml
    ;;
  mesh_file_size)
    truncate -s $((300 << 20)) big.stl
    world '{mesh: big.stl}'
    expect 34 'big\.stl: mesh file is 300 MiB, over the limit of 256 MiB' -- check w.yaml
    ;;
  mesh_importer_crash)
    # The test hook makes the importer process crash on this file: an error, not a crash.
    cp "$DATA/meshes/block.obj" crash-me.obj
    world '{mesh: crash-me.obj}'
    ASYMOV_TEST_MESH_IMPORTER_CRASH=crash-me \
      expect 30 "^w\.yaml:5:16: cannot load mesh 'crash-me\.obj': .*crash-me\.obj: the mesh importer crashed \(signal 11, SIGSEGV\)" -- check w.yaml
    ;;
  mesh_wrong_content)
    # A PLY file named .stl is refused, not read by another of assimp's importers.
    printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' >fake.stl
    world '{mesh: fake.stl}'
    expect 30 "fake\.stl: cannot read mesh" -- check w.yaml
    ;;
  cfg_huge_number)
    cp "$DATA/meshes/block.obj" env.obj
    cp "$DATA/meshes/offset_tetra.obj" robot.obj
    {
      printf '[problem]\nrobot = robot.obj\nworld = env.obj\n'
      for p in start goal; do
        printf '%s.x = %s\n%s.y = 0\n%s.z = 0\n%s.theta = 0\n' $p "$([[ $p == start ]] && echo 1e300 || echo 0)" $p $p $p
        printf '%s.axis.x = 0\n%s.axis.y = 0\n%s.axis.z = 1\n' $p $p $p
      done
      printf 'volume.min.x = -5\nvolume.min.y = -5\nvolume.min.z = -5\n'
      printf 'volume.max.x = 5\nvolume.max.y = 5\nvolume.max.z = 5\n'
    } >p.cfg
    expect 30 "^p\.cfg:4:10: 'start\.x' = '1e300' is not a finite number within \+-1e6" -- check p.cfg
    ;;
  plan_json_commas)
    { printf '{"schema": "asymov-plan/1", "plan": ['; head -c $((4 << 20)) /dev/zero | tr '\0' ','; printf ']}\n'; } >plan.json
    expect 34 '^plan\.json:1:[0-9]+: more than 1000000 YAML nodes' -- validate "$FB" plan.json
    ;;
  plan_json_huge_time)
    printf '{"schema": "asymov-plan/1", "plan": [{"action": "(x)", "start": 0, "end": 1e300}]}\n' >plan.json
    expect 30 '^plan\.json:1:[0-9]+: expected a number within \+-1e6 \(the limit\) for .end.' -- validate "$FB" plan.json
    ;;
  cli_nan)
    expect 35 "^--resolution: 'nan' is not a finite number" -- check "$FB" --resolution nan &&
      expect 35 "^--timeout: 'inf' is not a finite number" -- pddl-plan "$DATA/gripper/domain.pddl" "$DATA/gripper/p01.pddl" --timeout inf &&
      expect 35 "^--resolution: '1e300' is beyond \+-1e15" -- validate "$FB" plan.json --resolution 1e300 &&
      expect 35 "^--goal: number 1 'nan' is not a finite number; expected 4 numbers for robot 'forklift-1'$" -- plan "$FB" --robot forklift-1 --goal "nan 0 0 0" &&
      expect 35 "^--goal: number 2 '1e300' is beyond \+-1e6 \(the limit\); expected 4 numbers" -- plan "$FB" --robot forklift-1 --goal "0 1e300 0 0" &&
      expect 35 "^--goal: number 4 '1e400' is beyond \+-1e6" -- plan "$FB" --robot forklift-1 --goal "0 0 0 1e400" &&
      expect 35 "^--goal: number 3 'x' is not a number; expected 4 numbers" -- plan "$FB" --robot forklift-1 --goal "0 0 x 0"
    ;;
  script_frames)
    expect 35 "^asymov edit: --do: command 1 'frames 100000000': expected from 0 to 100000 frames \(the limit\)" -- edit "$FB" --headless --do 'frames 100000000' &&
      expect 35 "--do: command 1 'move-object flat-box nan 0 0': argument 2 'nan' is not a finite number" -- edit "$FB" --headless --do 'move-object flat-box nan 0 0'
    ;;
  *)
    echo "limits_test.sh: unknown case $CASE" >&2
    exit 2
    ;;
esac
