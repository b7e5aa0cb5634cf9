# ui/: the GL renderer, the editor panels, the planner worker thread and the GLFW / EGL
# contexts (issues 6 and 7). Nothing here yet: with ASYMOV_BUILD_UI=OFF this folder is not
# entered at all, and the headless faces in app/ build and run without it.
