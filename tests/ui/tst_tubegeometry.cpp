// SPDX-License-Identifier: BSD-3-Clause
#include "ui/scene/scenecontroller.h"
#include "ui/scene/tubegeometry.h"

#include <QtTest>

#include <cmath>

using coil::ui::buildTubeMesh;

class TestTubeGeometry : public QObject {
    Q_OBJECT
private slots:
    void openTubeHasRingsAndQuads()
    {
        const std::vector<QVector3D> centres{{0, 0, 0}, {0, 0, 1}, {0, 0, 2}, {0, 1, 3}};
        const auto mesh = buildTubeMesh(centres, {0.5f}, {}, 12, false);
        QCOMPARE(mesh.vertices.size(), std::size_t(4 * 12 * 6));
        QCOMPARE(mesh.indices.size(), std::size_t(3 * 12 * 6)); // 3 gaps between 4 rings
        for (std::size_t v = 0; v < mesh.vertices.size(); v += 6) {
            const QVector3D p(mesh.vertices[v], mesh.vertices[v + 1], mesh.vertices[v + 2]);
            const QVector3D n(mesh.vertices[v + 3], mesh.vertices[v + 4], mesh.vertices[v + 5]);
            QVERIFY(std::abs(n.length() - 1.0f) < 1e-5f);
            const QVector3D centre = centres[v / (12 * 6)];
            QVERIFY(std::abs((p - centre).length() - 0.5f) < 1e-5f);
            // The normal points away from the centre line.
            QVERIFY(QVector3D::dotProduct(p - centre, n) > 0.0f);
        }
        for (quint32 i : mesh.indices)
            QVERIFY(i < mesh.vertices.size() / 6);
    }

    void closedTubeJoinsTheEnds()
    {
        std::vector<QVector3D> ring;
        for (int i = 0; i < 30; ++i)
            ring.emplace_back(10.0f * std::cos(i * 0.2094395f), 10.0f * std::sin(i * 0.2094395f), 0.0f);
        const auto mesh = buildTubeMesh(ring, {0.3f}, {}, 8, true);
        QCOMPARE(mesh.indices.size(), std::size_t(30 * 8 * 6));
    }

    void perRingRadiiAndSideAxes()
    {
        const std::vector<QVector3D> centres{{0, 0, 0}, {0, 0, 5}};
        const std::vector<QVector3D> sides{{1, 0, 0}, {1, 0, 0}};
        const auto mesh = buildTubeMesh(centres, {1.0f, 2.0f}, sides, 4, false);
        // The first vertex of each ring lies along its side axis at its radius.
        QCOMPARE(QVector3D(mesh.vertices[0], mesh.vertices[1], mesh.vertices[2]), QVector3D(1, 0, 0));
        QCOMPARE(QVector3D(mesh.vertices[24], mesh.vertices[25], mesh.vertices[26]), QVector3D(2, 0, 5));
    }

    void degenerateInputGivesAnEmptyMesh()
    {
        QVERIFY(buildTubeMesh({{0, 0, 0}}, {1.0f}, {}, 8, false).vertices.empty());
        QVERIFY(buildTubeMesh({{0, 0, 0}, {1, 0, 0}}, {}, {}, 8, false).vertices.empty());
    }

    void pressureColoursRunFromBlueToRed()
    {
        const QColor low = coil::ui::pressureColor(0.0, 100.0);
        const QColor high = coil::ui::pressureColor(100.0, 100.0);
        QVERIFY(low.blue() > low.red());
        QVERIFY(high.red() > high.blue() && high.red() > high.green());
        QCOMPARE(coil::ui::pressureColor(250.0, 100.0), high); // clamped
        QCOMPARE(coil::ui::pressureColor(-5.0, 100.0), low);
    }
};

QTEST_GUILESS_MAIN(TestTubeGeometry)
#include "tst_tubegeometry.moc"
