# The app baseline (issue 16; the paper's Table II "App" row, Section IV-B): the whole board
# as an app taught in Franka Desk at one fixed board pose replays it. The board's pose is the
# taught one (TaughtBoard: configs/app_baseline.yaml), never looked for; each task pose is that
# pose composed with the board's geometry (configs/task_poses.yaml), fixed in the base frame
# as a Desk app's waypoints are. `rgc bench rgc:app.yaml --placement replaced` puts the board
# back at the taught pose with a person's error, `--placement random` anywhere in the
# placement region (README: Benchmarks).
#
# Kept from taskboard.yaml (a Desk app has them too: contact-triggered moves, grasps with a
# force, insertion blocks with a search pattern): the same task subtrees' picks
# (tasks/*.yaml's pick_key, pick_plug, pick_cell), the lid (open_lid), the button presses
# (press_button: a press until the force is felt), and each insertion's single attempt: the
# PCAC insertion with its wiggle and its spiral search on the rim, at the search's fixed
# largest radius (no belief to size it from). Also the planner's world model (UpdateWorld),
# which moves nothing: a taught app's waypoints go around the lid because the person taught
# them so.
# Removed: the localization (LocateBoard, RefineBoard: no camera, no touch of the housing),
# Algorithm 1 (no RetryAdaptPose: insert_*_once is its child alone), the recoveries (no
# second pick after relocalize, no second insertion after back_off) and the belief's
# learning from the tasks (no ObserveFeature). A task that fails fails the run.
# The steps after each insertion (turn, release, retreat) are written out here as in the
# task trees, without their recovery fallbacks; the subtree call names (start, key, plug,
# batteries/cell 1, ..., stop) are taskboard.yaml's, so that the bench's summary finds them.
include: [tasks/buttons.yaml, tasks/key.yaml, tasks/plug.yaml, tasks/batteries.yaml]
main: app
trees:
  app:
    root:
      sequence:
        name: app
        children:
          - TaughtBoard: {name: taught board}
          - subtree: {tree: press_button, name: start, params: {button: button_blue}}
          - subtree: {tree: app_key, name: key}
          - subtree: {tree: app_plug, name: plug}
          - subtree: {tree: app_batteries, name: batteries}
          - subtree: {tree: press_button, name: stop, params: {button: button_red}}
          - MoveHome: {name: home}
  app_key:
    root:
      sequence:
        name: key
        children:
          - subtree: {tree: pick_key, name: pick}
          - UpdateWorld: {name: key taken, params: {remove: [key_in_holder]}}
          - subtree: {tree: insert_key_once, name: insert}
          # +90 deg about the board normal = -90 deg about the hand z, which points down
          - Turn: {name: turn key, params: {angle_deg: -90.0}}
          - GripperMove: {name: release key, params: {width: 0.03, speed: 0.1}}
          - UpdateWorld: {name: key in lock, params: {add: [key_in_lock]}}
          - MoveLinear: {name: retreat, params: {axis: z, frame: board, distance: 0.06,
                                                 speed: 0.25, acceleration: 2.0, settle: false}}
  app_plug:
    root:
      sequence:
        name: plug
        children:
          - subtree: {tree: pick_plug, name: pick}
          - UpdateWorld: {name: plug taken, params: {remove: [plug_start]}}
          - subtree: {tree: insert_plug_once, name: insert}
          - GripperMove: {name: release plug, params: {width: 0.03, speed: 0.1}}
          - UpdateWorld: {name: plug seated, params: {add: [plug_target]}}
          - MoveLinear: {name: retreat, params: {axis: z, frame: board, distance: 0.06,
                                                 speed: 0.25, acceleration: 2.0, settle: false}}
  app_cell:
    # as batteries.yaml's cell: turns, further ways to turn the grip after the nominal one
    params: {cell: battery_1, hole: storage_1, turns: []}
    root:
      sequence:
        name: ${cell} to ${hole}
        children:
          - subtree: {tree: pick_cell, name: pick, params: {cell: "${cell}", turns: "${turns}"}}
          - UpdateWorld: {name: cell in hand, params: {add: [cell_in_hand]}}
          - subtree: {tree: insert_cell_once, name: insert, params: {hole: "${hole}"}}
          - GripperMove: {name: release, params: {width: 0.03, speed: 0.1}}
          - UpdateWorld: {name: cell stored, params: {add: ["cell_in_${hole}"], remove: [cell_in_hand]}}
          - MoveLinear: {name: retreat, params: {axis: z, frame: board, distance: 0.06,
                                                 speed: 0.25, acceleration: 2.0, settle: false}}
  app_batteries:
    root:
      sequence:
        name: batteries
        children:
          - subtree: {tree: open_lid}
          - subtree: {tree: app_cell, name: cell 1, params: {cell: battery_1, hole: storage_1}}
          # a diagonal grip before the half turn, whose camera would meet the open lid
          - subtree:
              tree: app_cell
              name: cell 2
              params: {cell: battery_2, hole: storage_2, turns: [-40.0, 40.0]}
