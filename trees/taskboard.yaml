# The whole Robothon 2021 task board, as the paper's Task Scheduler runs it (Section III-B):
# locate the board (the camera, then touch), then each task in turn (a failed pick or
# insertion is tried once more after backing off); the judge's trial runs from the blue
# button to the red one. Each task is a subtree of its own file under tasks/, runnable alone.
include: [tasks/localize.yaml, tasks/buttons.yaml, tasks/key.yaml, tasks/plug.yaml,
          tasks/batteries.yaml]
main: taskboard
trees:
  taskboard:
    root:
      sequence:
        name: taskboard
        children:
          - subtree: {tree: localize}
          - subtree: {tree: press_button, name: start, params: {button: button_blue}}
          - subtree: {tree: key}
          - subtree: {tree: plug}
          - subtree: {tree: batteries}
          - subtree: {tree: press_button, name: stop, params: {button: button_red}}
          - MoveHome: {name: home}
