# The key: grasp it in its holder, insert it in the lock with Algorithm 1 (RetryAdaptPose
# around a PCAC insertion with wiggle), turn it 90 deg, let go.
# Runnable alone: `rgc run trees/tasks/key.yaml` locates the board and starts the trial
# (blue button) first, so the judge latches the key switch.
# Parameters: key, lock: the task poses of the key in its holder and of the keyhole;
# angle_deg: the turn about the hand's z once inserted (+90 deg about the board normal);
# pick: the tree that picks it (taskboard_fast.yaml's opens the fingers on the way); retreat:
# how far the hand backs off once it has let go, m.
include: [buttons.yaml, localize.yaml]
main: key_alone
trees:
  key:
    params: {key: key, lock: keyhole, angle_deg: -90.0, pick: pick_key, retreat: 0.06}
    root:
      sequence:
        name: key
        children:
          # a failed pick backs off, finds the board again by touch and picks once more
          - selector:
              name: pick key
              children:
                - subtree: {tree: "${pick}", name: pick, params: {key: "${key}"}}
                - sequence:
                    name: pick again
                    children:
                      - subtree: {tree: relocalize}
                      - subtree: {tree: "${pick}", name: pick, params: {key: "${key}"}}
          - UpdateWorld: {name: key taken, params: {remove: [key_in_holder]}}
          - selector:
              name: insert key
              children:
                - subtree: {tree: insert_key, name: insert, params: {lock: "${lock}"}}
                - sequence:
                    name: insert again
                    children:
                      - subtree: {tree: back_off}
                      - subtree: {tree: insert_key, name: insert, params: {lock: "${lock}"}}
          # the fingers centre the bow along their closing axis (the task's y): in the keyway,
          # the hand's y is the keyhole's, within the keyway's clearance
          - ObserveFeature: {name: keyhole seen, params: {task: "${lock}", axes: [y], sigma: 0.0004}}
          # +90 deg about the board normal = -90 deg about the hand z, which points down
          - Turn: {name: turn key, params: {angle_deg: "${angle_deg}"}}
          - GripperMove: {name: release key, params: {width: 0.03, speed: 0.1}}
          - UpdateWorld: {name: key in lock, params: {add: [key_in_lock]}}
          - MoveLinear: {name: retreat, params: {axis: z, frame: board, distance: "${retreat}",
                                                 speed: 0.25, acceleration: 2.0, settle: false}}
  pick_key:
    params: {key: key}
    root:
      sequence:
        name: pick key
        children:
          - GripperMove: {name: open, params: {width: 0.03, speed: 0.1}}
          # the grip is symmetric; keep room on the wrist for the 90 deg turn to come
          - MoveToTaskPose:
              name: over key
              params: {task: "${key}", height: 0.06, symmetric: true, wrist_room_deg: -100.0,
                       nearest: home}
          # the last 2 cm, where the fingers pass the bow (24 mm tall), at 0.12 m/s as the
          # whole line was (0.72 s; now 0.52 s)
          - MoveLinear: {name: down to key, params: {axis: z, frame: board, distance: -0.06,
                                                     speed: 0.3, acceleration: 3.0,
                                                     final_distance: 0.02, final_speed: 0.12}}
          - Grasp: {name: grasp key, params: {width: 0.003, force: 60.0, eps: 0.0025}}
          - MoveLinear: {name: lift key, params: {axis: z, frame: board, distance: 0.06,
                                                  speed: 0.2, acceleration: 1.5}}
  insert_key:
    params: {lock: keyhole}
    root:
      retry_adapt:
        name: insert key (Algorithm 1)
        ports: {offset: "{key_offset}"}
        params: {n_max: 5, delta: 0.0005, axis: x, pattern: alternating}
        child: &insert_key_attempt
          sequence:
            name: attempt
            children:
              - MoveToTaskPose:
                  name: pre-insertion
                  ports: {offset: "{key_offset}"}
                  params: {task: "${lock}", height: 0.024, planned: false,
                           symmetric: true, wrist_room_deg: -100.0}
              # on the cylinder's top, a light spiral in the hole's plane, sized from the
              # belief's uncertainty, until the tip drops into the keyway; the tip meets the
              # cylinder 2.5-9.0 mm below the start (a rest at 0.1 mm is the key in the air).
              # The way down pushes with the task's 6 N: at the spiral's 3 N the joints'
              # friction held the key in the air 1.5-2.7 mm below its start (seed 9323, real),
              # a rest the depth alone cannot tell from the cylinder's (the task's speed limit,
              # configs/pcac.yaml, keeps the landing as slow as at 3 N). The spiral runs at
              # 3 mm/s: at 5 mm/s the tip crossed the keyway's +-0.3 mm in 0.1 s while the
              # friction-held arm came down at 2-3 mm/s, and passed over it within 0.07 mm of
              # its axis without dropping in (seed 9316); timeout_s covers the slower spiral
              # to search_radius_max.
              # In, the key is at 23.1-23.6 mm within 0.5 s and creeps on to about 23.8 mm
              # under the wiggle (seed 9306, real): 23.0 mm is in (the turn goes on pressing
              # it home); at 23.8 mm, 2 of the 4 watched (seeds 9300, 9306) timed out 0.1-0.5
              # mm short.
              # The fingers centre the bow across their faces only: along them (the task's x) the
              # key keeps its place in the holder, whose play is 0.8 mm a side (the board's
              # drawing, configs/taskboard.yaml): grip_sigma 0.8 / sqrt(3) = 0.46 mm, so the
              # spiral reaches 1.7 mm where the board belief alone gave 1.0. Tuning seeds 9302,
              # 9317 and 9323 lost their key to the 1.0 mm spiral: there the tip came to rest
              # 1.2-2.5 mm from the keyhole (the simulator's truth, read for the diagnosis
              # only), 1.0 mm of it the key's place in the grip (9302), the rest the hand's own
              # drift on the way down under the wiggle (the set point minus the hand, measured
              # by the controller: up to 1.8 mm). At 1.7 mm the range solved 22 of 24 (20 of
              # 24 at 1.0); the seeds that need no wide search run as before
              - Insert:
                  name: insert
                  params: {pcac: insert_key, z_lim: 0.023, t_lim: 6.0, search: spiral,
                           search_force: 3.0, approach_force: 6.0, search_pitch: 0.0005,
                           search_speed: 0.003,
                           drop: 0.006, rest_from: 0.001, grip_sigma: 0.00046,
                           timeout_s: 45.0}
  # one attempt of the same insertion, without Algorithm 1 around it (the app baseline,
  # trees/app.yaml): the attempt above, shared by the YAML anchor
  insert_key_once:
    params: {lock: keyhole}
    root: *insert_key_attempt
  key_alone:
    root:
      sequence:
        children:
          - subtree: {tree: localize}
          - subtree: {tree: press_button, params: {button: button_blue}}
          - subtree: {tree: key}
