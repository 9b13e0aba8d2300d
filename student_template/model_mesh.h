// model_mesh.h: the animated model, a paper plane (model units).
// モデルデータ（紙飛行機）。編集不要です。 Do not edit.
// The nose points along +z, the fin along +y. kfgrade reads this file too,
// to tell a student how far the model's vertices land from the reference's.
#pragma once

static const float kModelVertices[][3] = {
    {0.0f, 0.0f, 1.0f},    // 0 nose
    {-0.8f, 0.0f, -0.6f},  // 1 left wing tip
    {0.8f, 0.0f, -0.6f},   // 2 right wing tip
    {0.0f, -0.25f, -0.6f}, // 3 keel
    {0.0f, 0.45f, -0.6f},  // 4 fin top
    {0.0f, 0.0f, -0.45f},  // 5 tail
};

static const int kModelFaces[][3] = {
    {0, 1, 5}, // left wing
    {0, 5, 2}, // right wing
    {0, 3, 5}, // keel
    {0, 5, 4}, // fin
};

static const float kModelFaceColors[][3] = {
    {0.9f, 0.3f, 0.2f},
    {0.2f, 0.5f, 0.9f},
    {0.9f, 0.8f, 0.2f},
    {0.3f, 0.8f, 0.3f},
};
