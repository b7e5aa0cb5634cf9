#include "render/imgui_layer.hpp"

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <epoxy/gl.h>
#include <imgui.h>

#include <cstdint>
#include <stdexcept>

namespace asymov::ui {

namespace {
bool g_alive = false;  // one ImGui context at a time (its state is global)
bool g_glfw = false;
ImTextureID g_font_tex = nullptr;  // the font atlas whose filtering was set
}  // namespace

ImGuiLayer::ImGuiLayer(GLFWwindow* window) {
  if (g_alive) throw std::logic_error("ImGuiLayer: only one may exist at a time");
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 4.0f;
  g_glfw = window != nullptr;
  if (g_glfw) ImGui_ImplGlfw_InitForOpenGL(window, true);
  if (!ImGui_ImplOpenGL3_Init("#version 330 core")) {
    if (g_glfw) ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    throw std::runtime_error("ImGui's OpenGL 3 backend does not start (is libGL.so.1 installed?)");
  }
  g_alive = true;
}

ImGuiLayer::~ImGuiLayer() {
  ImGui_ImplOpenGL3_Shutdown();
  if (g_glfw) ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  g_alive = false;
  g_font_tex = nullptr;
}

void ImGuiLayer::begin_frame(int width, int height, float dt) {
  ImGui_ImplOpenGL3_NewFrame();  // (re)creates the font atlas texture when it is missing
  // ImGui draws every glyph and panel on whole pixels at the atlas' own scale, so nearest
  // sampling gives the same picture as the backend's linear filter at a quarter of the texture
  // reads — on llvmpipe the UI's fill is most of a frame.
  if (ImTextureID t = ImGui::GetIO().Fonts->TexID; t && t != g_font_tex) {
    GLint bound = 0;
    glGetIntegerv(GL_TEXTURE_BINDING_2D, &bound);
    glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(reinterpret_cast<std::uintptr_t>(t)));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(bound));
    g_font_tex = t;
  }
  if (g_glfw) {
    ImGui_ImplGlfw_NewFrame();
  } else {
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
    io.DisplayFramebufferScale = ImVec2(1, 1);
    io.DeltaTime = dt > 0 ? dt : 1.0f / 60.0f;
  }
  ImGui::NewFrame();
}

void ImGuiLayer::end_frame(bool draw) {
  ImGui::Render();
  if (draw) ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

void status_panel(const std::string& title,
                  const std::vector<std::pair<std::string, std::string>>& rows) {
  ImGui::SetNextWindowPos(ImVec2(12, 12), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.78f);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                                 ImGuiWindowFlags_NoSavedSettings |
                                 ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav |
                                 ImGuiWindowFlags_NoMove;
  if (ImGui::Begin("##status", nullptr, flags)) {
    ImGui::TextUnformatted(title.c_str());
    ImGui::Separator();
    if (ImGui::BeginTable("##rows", 2)) {
      for (const auto& [k, v] : rows) {
        ImGui::TableNextRow();
        ImGui::TableSetColumnIndex(0);
        ImGui::TextDisabled("%s", k.c_str());
        ImGui::TableSetColumnIndex(1);
        ImGui::TextUnformatted(v.c_str());
      }
      ImGui::EndTable();
    }
  }
  ImGui::End();
}

}  // namespace asymov::ui
