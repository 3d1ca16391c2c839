# The whole board for speed (issue 15): the tasks of taskboard.yaml in the same order (the
# firmware's only constraints: the blue button first, with key and plug at home; red last),
# with what overlaps where it safely can, and shorter approaches:
# - the fingers open (or close, for a button) while the arm moves over the next part: the
#   planner checked the motion at the fingers' width when it started, so a gripper that opens
#   on the way is a few mm wider than the path it checked (the approaches keep 3-5 cm above
#   the parts, the obstacles are padded 1 cm);
# - the hand stops 4-5 cm above the plug and the cells instead of 6-8 cm (the key's and the
#   buttons' approaches stay: 4 cm above the key is inside the planner's keep-out box around
#   its holder, and 3 cm above a button a line was blocked 6 mm short), and backs off 4 cm after
#   a task instead of 5-6 cm (the pads are 22 mm tall; the key's bow stands 24 mm);
# - the motion over the key, the plug or a cell ends as it has played (settle: false, the hand
#   within 1 mm) and the line down starts from its set point (start: set_point), taking out the
#   rest of its error: joint 7's friction lag had taken 0.2-0.4 s to settle out at each (0.1-0.2
#   s since the joint hold's integral rate is 10/s; over the key it saved 0.46 s on the tuning
#   seeds' median). The default tree keeps settling: with this in its plug, lid, cells and holes
#   (and even without it in the key and buttons) it lost 1 board in 24 on the tuning seeds and
#   1 on 9400-9423, for 1.6-1.9 s on the median trial. Over a button the same gained nothing
#   (the line down then waited as long as the motion had), so those settle;
# - as in taskboard.yaml, the lines down cross the air at 0.3 m/s (3 m/s^2) and meet the part
#   over their last 1.5-2 cm at the speed the whole line used to run (final_distance,
#   final_speed);
# - a lift that a joint motion follows does not wait for the arm to still (0.2 s each). The
#   default tree's lifts settle: unsettled, its plug (seed 0, ideal) jammed 0.5 mm short in
#   every attempt.
# The tasks are taskboard.yaml's subtrees, given these picks and retreats; the insertions
# (Algorithm 1), the lid and the localization are theirs unchanged. The default tree stays
# taskboard.yaml: `rgc bench rgc:taskboard_fast.yaml` compares the two.
include: [tasks/localize.yaml, tasks/buttons.yaml, tasks/key.yaml, tasks/plug.yaml,
          tasks/batteries.yaml]
main: taskboard_fast
trees:
  taskboard_fast:
    root:
      sequence:
        name: taskboard fast
        children:
          - subtree: {tree: localize}
          - subtree: {tree: fast_press_button, name: start, params: {button: button_blue}}
          - subtree: {tree: key, name: fast_key, params: {pick: fast_pick_key, retreat: 0.04}}
          - subtree: {tree: plug, name: fast_plug, params: {pick: fast_pick_plug, retreat: 0.04}}
          - subtree:
              tree: batteries
              name: fast_batteries
              params: {pick: fast_pick_cell, retreat: 0.04}
          - subtree: {tree: fast_press_button, name: stop, params: {button: button_red}}
          - MoveHome: {name: home}
  fast_press_button:
    params: {button: button_blue}
    root:
      sequence:
        name: press ${button}
        children:
          - parallel:
              name: over ${button}, fingers closing
              children:
                - GripperMove: {name: close fingers, params: {width: 0.0, speed: 0.1}}
                - MoveToTaskPose:
                    name: over button
                    params: {task: "${button}", height: 0.05, approach: 0.048, symmetric: true,
                             symmetric_policy: fallback}
          - MoveLinear: {name: down to button, params: {axis: z, frame: board, distance: -0.05,
                                                        speed: 0.3, acceleration: 3.0,
                                                        final_distance: 0.015, final_speed: 0.1,
                                                        tolerance: 0.005}}
          - PressButton: {params: {hold_s: 0.3, reached: 0.8}}
          - MoveLinear: {name: retreat, params: {axis: z, frame: board, distance: 0.04,
                                                 speed: 0.25, acceleration: 2.0, settle: false}}
  fast_pick_key:
    params: {key: key}
    root:
      sequence:
        name: pick key
        children:
          - parallel:
              name: over key, fingers opening
              children:
                - GripperMove: {name: open, params: {width: 0.03, speed: 0.1}}
                - MoveToTaskPose:
                    name: over key
                    params: {task: "${key}", height: 0.06, symmetric: true, wrist_room_deg: -100.0,
                             nearest: home, settle: false}
          - MoveLinear: {name: down to key, params: {axis: z, frame: board, distance: -0.06,
                                                     speed: 0.3, acceleration: 3.0,
                                                     final_distance: 0.02, final_speed: 0.12,
                                                     start: set_point}}
          - Grasp: {name: grasp key, params: {width: 0.003, force: 60.0, eps: 0.0025}}
          - MoveLinear: {name: lift key, params: {axis: z, frame: board, distance: 0.06,
                                                  speed: 0.2, acceleration: 1.5, settle: false}}
  fast_pick_plug:
    params: {from: plug_start}
    root:
      sequence:
        name: pick plug
        children:
          - parallel:
              name: over plug, fingers opening
              children:
                - GripperMove: {name: open, params: {width: 0.03, speed: 0.1}}
                - MoveToTaskPose:
                    name: over plug
                    params: {task: "${from}", height: 0.04, symmetric: true, nearest: home,
                             settle: false}
          - MoveLinear: {name: down to plug, params: {axis: z, frame: board, distance: -0.04,
                                                      speed: 0.3, acceleration: 3.0,
                                                      final_distance: 0.02, final_speed: 0.12,
                                                      start: set_point}}
          - Grasp: {name: grasp plug, params: {width: 0.012, force: 60.0, eps: 0.002}}
          - PullOut: {name: pull plug, params: {distance: 0.02}}
          - MoveLinear: {name: lift plug, params: {axis: z, frame: board, distance: 0.04,
                                                   speed: 0.2, acceleration: 1.5, settle: false}}
  fast_pick_cell:
    params: {cell: battery_1, turns: []}
    root:
      sequence:
        name: pick ${cell}
        children:
          - parallel:
              name: over ${cell}, fingers opening
              children:
                - GripperMove: {name: open, params: {width: 0.024, speed: 0.1}}
                - MoveToTaskPose:
                    name: over cell
                    params: {task: "${cell}", height: 0.05, turns_deg: "${turns}", symmetric: true,
                             symmetric_policy: fallback, settle: false}
          - MoveLinear: {name: down to cell, params: {axis: z, frame: board, distance: -0.05,
                                                      speed: 0.3, acceleration: 3.0,
                                                      final_distance: 0.02, final_speed: 0.12,
                                                      start: set_point}}
          - Grasp: {name: grasp cell, params: {width: 0.0145, force: 30.0, eps: 0.002}}
          - PullOut: {name: pull cell, params: {distance: 0.03, force: 10.0}}
          - MoveLinear: {name: lift cell, params: {axis: z, frame: board, distance: 0.03,
                                                   speed: 0.2, acceleration: 1.5, settle: false}}
