# The Ethernet plug: grasp its boot in the start port, pull it out, insert it in the target
# port with Algorithm 1 (RetryAdaptPose around a PCAC insertion with wiggle), let go.
# Runnable alone: `rgc run trees/tasks/plug.yaml` locates the board and starts the trial.
# Parameters: from, to: the task poses (configs/task_poses.yaml) of the port the plug is taken
# from and of the port it goes to; {from: plug_target, to: plug_start} moves it back; pick:
# the tree that picks it (taskboard_fast.yaml's opens the fingers on the way); retreat: how
# far the hand backs off once it has let go, m.
include: [buttons.yaml, localize.yaml]
main: plug_alone
trees:
  plug:
    params: {from: plug_start, to: plug_target, pick: pick_plug, retreat: 0.06}
    root:
      sequence:
        name: plug
        children:
          # a failed pick backs off, finds the board again by touch and picks once more
          - selector:
              name: pick plug
              children:
                - subtree: {tree: "${pick}", name: pick, params: {from: "${from}"}}
                - sequence:
                    name: pick again
                    children:
                      - subtree: {tree: relocalize}
                      - subtree: {tree: "${pick}", name: pick, params: {from: "${from}"}}
          - UpdateWorld: {name: plug taken, params: {remove: ["${from}"]}}
          - selector:
              name: insert plug
              children:
                - subtree: {tree: insert_plug, name: insert, params: {to: "${to}"}}
                - sequence:
                    name: insert again
                    children:
                      - subtree: {tree: back_off}
                      - subtree: {tree: insert_plug, name: insert, params: {to: "${to}"}}
          # the fingers centre the boot along their closing axis (the task's y): seated, the
          # hand's y is the port's
          - ObserveFeature: {name: port seen, params: {task: "${to}", axes: [y], sigma: 0.0005}}
          - GripperMove: {name: release plug, params: {width: 0.03, speed: 0.1}}
          - UpdateWorld: {name: plug seated, params: {add: ["${to}"]}}
          - MoveLinear: {name: retreat, params: {axis: z, frame: board, distance: "${retreat}",
                                                 speed: 0.25, acceleration: 2.0, settle: false}}
  pick_plug:
    params: {from: plug_start}
    root:
      sequence:
        name: pick plug
        children:
          - GripperMove: {name: open, params: {width: 0.03, speed: 0.1}}
          - MoveToTaskPose:
              name: over plug
              params: {task: "${from}", height: 0.06, symmetric: true, nearest: home}
          # the last 2 cm, where the fingers pass the plug, at 0.12 m/s as the whole line was
          - MoveLinear: {name: down to plug, params: {axis: z, frame: board, distance: -0.06,
                                                      speed: 0.3, acceleration: 3.0,
                                                      final_distance: 0.02, final_speed: 0.12}}
          - Grasp: {name: grasp plug, params: {width: 0.012, force: 60.0, eps: 0.002}}
          - PullOut: {name: pull plug, params: {distance: 0.02}}
          # settled, though a joint motion follows: unsettled (as the fast tree's), seed 0's plug
          # (ideal) jammed 0.5 mm short in all 16 attempts where it went in at the 6th
          - MoveLinear: {name: lift plug, params: {axis: z, frame: board, distance: 0.04,
                                                   speed: 0.2, acceleration: 1.5}}
  insert_plug:
    params: {to: plug_target}
    root:
      retry_adapt:
        name: insert plug (Algorithm 1)
        ports: {offset: "{plug_offset}"}
        params: {n_max: 8, delta: 0.0005, pattern: spiral}
        child: &insert_plug_attempt
          sequence:
            name: attempt
            children:
              - MoveToTaskPose:
                  name: pre-insertion
                  ports: {offset: "{plug_offset}"}
                  params: {task: "${to}", height: 0.019, planned: false,
                           symmetric: true}
              - Insert:
                  name: insert
                  # on the port's rim, a light spiral in its plane, sized from the belief's
                  # uncertainty, until the plug drops in; then the 14 N push over the latch,
                  # 1 mm short of the seat (at 16.5 mm the latch was not over in 3 of 20).
                  # The plug's nose starts 3.5 mm above the port: a rest shallower than 1.5 mm
                  # is the plug in the air (false rests at 0-0.3 mm, the spiral then dragged
                  # it off the mouth). A rest in the mouth (the nose 1-2.3 mm down its lead-in,
                  # wedged by friction) or deeper (the detent's teeth on the walls, 9.5-10.8
                  # mm) stays under the search's 3 N: the 14 N press first takes it in
                  # (seeds 9300-9306, real). A rest 15 mm down or deeper that the press leaves
                  # there is the plug seated: where the plug sits lower in the grip, its seat
                  # lies short of z_lim (ideal seeds 5009-5024: seated at 15.6-17.9 mm, then
                  # searched for, pulled out, tried again and lost)
                  params: {pcac: insert_plug, z_lim: 0.018, t_lim: 3.0, search: spiral,
                           search_force: 3.0, search_pitch: 0.0015, search_speed: 0.005,
                           drop: 0.0015, rest_from: 0.0015, press_s: 0.3, seated_from: 0.015,
                           timeout_s: 12.0}
  # one attempt of the same insertion, without Algorithm 1 around it (the app baseline,
  # trees/app.yaml): the attempt above, shared by the YAML anchor
  insert_plug_once:
    params: {to: plug_target}
    root: *insert_plug_attempt
  plug_alone:
    root:
      sequence:
        children:
          - subtree: {tree: localize}
          - subtree: {tree: press_button, params: {button: button_blue}}
          - subtree: {tree: plug}
